#!/usr/bin/env bash
# The grid commands give the same rows under MPI as in one process (issue 4):
# runs each with `spherecover` and with `mpirun -np 2 spherecover-mpi`,
# strips the fields that are timings (named *seconds*), and compares. Also
# resumes an MPI run from a partial table written by the single process, and
# checks that a usage error is reported once with exit code 2.
#   grid_identical_test.sh SPHERECOVER SPHERECOVER_MPI MPIRUN WORK_DIR [full|instrumented]
# "instrumented" (the sanitizer build) runs smaller grids: the table to 5-D
# with a work budget of 3e3 (so 4-D and 5-D are estimated, as 7-D is at
# 2e6) and the study in 2-D and 3-D only: the same code paths (exact, estimated and
# not-computed counts; budget searches) in a fraction of the 98 s this test
# took under AddressSanitizer at 11c7d71.
set -euo pipefail
sc=$1 scmpi=$2 mpirun=$3 work=$4 grid=${5:-full}
table_dims=1-7 budget=2e6 study_dims=2,3,5,24
if [ "$grid" = instrumented ]; then
  table_dims=1-5 budget=3e3 study_dims=2,3
  echo "grid_identical_test: instrumented build: table --dims $table_dims --budget $budget, study --dims $study_dims"
fi
rm -rf "$work" && mkdir -p "$work"
# Open MPI refuses root without --allow-run-as-root; --oversubscribe lets
# two ranks run where fewer slots are detected (a container, a 1-core CI).
mpi=("$mpirun" -np 2 --oversubscribe)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)

strip() {  # the rows of a table or study file, without timing fields
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items() if "seconds" not in k}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
doc = json.load(open(sys.argv[1]))
if isinstance(doc, dict) and "rows" in doc:
    doc = {k: v for k, v in doc.items() if k in ("rows", "budgets")}
# The study's measured policy times are timings as a whole (docs/study.md).
if isinstance(doc, dict):
    doc.pop("timings", None)
print(json.dumps(clean(doc), sort_keys=True, indent=1))
PY
}

compare() {  # name file_a file_b
  if ! diff <(strip "$2") <(strip "$3") > "$work/$1.diff"; then
    echo "FAIL $1: rows differ between one process and MPI:"; head -40 "$work/$1.diff"; exit 1
  fi
  echo "ok   $1: $(strip "$2" | grep -c '"dim"') rows identical"
  [ "$(strip "$2" | grep -c '"dim"')" -gt 0 ] || { echo "FAIL $1: no rows compared"; exit 1; }
}

# table: a grid with exact, estimated and not-computed counts (n = 1..7).
args=(table --dims "$table_dims" --ratios 1.25,2 --budget "$budget" --refine-max-dim 2 --refine-max-count 12)
"$sc" "${args[@]}" --out "$work/one" --json > "$work/one.json" 2> "$work/one.err"
"${mpi[@]}" "$scmpi" "${args[@]}" --out "$work/mpi" --json > "$work/mpi.json" 2> "$work/mpi.err"
compare table-file "$work/one/covering_table.json" "$work/mpi/covering_table.json"
compare table-stdout "$work/one.json" "$work/mpi.json"
grep -q "on 2 MPI ranks" "$work/mpi.err" || { echo "FAIL: the MPI run did not use 2 ranks"; cat "$work/mpi.err"; exit 1; }

# Resume: MPI completes a table that a single process started.
"$sc" table --dims 1-3 --ratios 1.25,2 --budget "$budget" --refine-max-dim 2 --refine-max-count 12 \
  --out "$work/resume" > /dev/null 2>&1
"${mpi[@]}" "$scmpi" "${args[@]}" --out "$work/resume" --json > "$work/resume.json" 2> "$work/resume.err"
grep -q "6 already in" "$work/resume.err" || { echo "FAIL: resume did not reuse the 6 rows"; cat "$work/resume.err"; exit 1; }
compare table-resumed "$work/one/covering_table.json" "$work/resume/covering_table.json"

# study: counts, bounds and budget searches over a small grid (its policy
# timings are measurements, so they are left out of the comparison).
# 100 estimate paths: the comparison does not need precise estimates, and the
# default 4000 take minutes in 24-D under the sanitizers. Refinement from at
# most 9 centres: the default 30 would refine the 3-D rows from 11 and 15
# centres, and the refined part of the 2-D and 3-D budget rows of B = 10 run
# (seconds each in Release, minutes under the sanitizers), for no difference
# in what is compared.
sargs=(study --dims "$study_dims" --l-delta 0.1,0.3 --mu-ratio 0.5 --budgets 10,100 --timing-samples 1 --estimate-paths 100 --refine-max-count 9 --one-sided-rate 1 --no-plots)
"$sc" "${sargs[@]}" --out "$work/study-one" > /dev/null 2> "$work/study-one.err"
"${mpi[@]}" "$scmpi" "${sargs[@]}" --out "$work/study-mpi" > /dev/null 2> "$work/study-mpi.err"
compare study-file "$work/study-one/study.json" "$work/study-mpi/study.json"
grep -q "MPI rank" "$work/study-mpi.err" || { echo "FAIL: the MPI study did not run on MPI ranks"; cat "$work/study-mpi.err"; exit 1; }

# A usage error: exit code 2, reported by rank 0 only.
set +e
"${mpi[@]}" "$scmpi" table --dims 0 --out "$work/bad" > /dev/null 2> "$work/bad.err"
code=$?
set -e
[ "$code" = 2 ] || { echo "FAIL: usage error gave exit code $code, not 2"; cat "$work/bad.err"; exit 1; }
[ "$(grep -c 'spherecover-mpi: --dims' "$work/bad.err")" = 1 ] ||
  { echo "FAIL: the error was not printed exactly once"; cat "$work/bad.err"; exit 1; }
echo "ok   usage error: exit 2, one message"
echo "grid_identical_test: ok"
