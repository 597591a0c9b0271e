#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root):
#   bash tools/run.sh main      install what is missing, build, run the main job
#   bash tools/run.sh test      install what is missing, build, run the test suite
#   bash tools/run.sh sanitize  the whole test suite under AddressSanitizer and
#                               UndefinedBehaviorSanitizer (g++, build-asan)
#   bash tools/run.sh tsan      the concurrency and thread-pool tests under
#                               ThreadSanitizer (g++, build-tsan)
#   bash tools/run.sh fuzz      the libFuzzer targets of tests/fuzz, each for
#                               $SPHERECOVER_FUZZ_SECONDS s (default 60; clang, build-fuzz)
# Every dependency comes from Debian's archive; nothing else is downloaded.
# The build trees can be moved with SPHERECOVER_BUILD_DIR (main, test, build),
# SPHERECOVER_ASAN_BUILD_DIR, SPHERECOVER_TSAN_BUILD_DIR and
# SPHERECOVER_FUZZ_BUILD_DIR. docs/reliability.md describes the last three modes.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-main}
case "$mode" in main|test|build|sanitize|tsan|fuzz) ;;
  *) echo "usage: bash tools/run.sh main|test|build|sanitize|tsan|fuzz" >&2; exit 2;; esac

deps="build-essential cmake ninja-build pkg-config libeigen3-dev libcgal-dev libsuitesparse-dev libceres-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libgmp-dev libcdd-dev
      libboost-dev python3-matplotlib python3-numpy coinor-libipopt-dev
      libopenmpi-dev openmpi-bin doxygen pybind11-dev python3-pybind11 python3-dev python3-pytest
      clang-format"
# Only the modes that need them install the sanitizer runtimes and clang, so
# the README's main command stays lean.
case "$mode" in
  sanitize) deps="$deps libasan8 libubsan1" ;;
  tsan) deps="$deps libtsan2" ;;
  fuzz) deps="$deps clang-14 libclang-rt-14-dev" ;;
esac
missing=""
for p in $deps; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "run.sh: installing from Debian:$missing" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
fi

# Sanitizer reports: every report also goes to a file under $1 (log_path), so
# a report in a child process whose exit status a test expects to be non-zero
# (the CLI tests) still fails the stage; exitcode=66 marks sanitizer exits.
sanitizer_env() {
  local logs=$1
  rm -rf "$logs" && mkdir -p "$logs"
  export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:exitcode=66:detect_leaks=1:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=1:log_path=$logs/asan"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=66:log_path=$logs/ubsan"
  export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
  export TSAN_OPTIONS="halt_on_error=1:exitcode=66:second_deadlock_stack=1:log_path=$logs/tsan"
}
# Fails (after printing them) if any sanitizer report was written.
check_sanitizer_logs() {
  local logs=$1
  if [ -n "$(ls -A "$logs")" ]; then
    for f in "$logs"/*; do echo "==== $f"; cat "$f"; done
    echo "run.sh $mode: sanitizer reports above (also in $logs)" >&2
    return 1
  fi
}
# Sanitizer builds: optimised enough to be quick, with line numbers in
# reports. -g1 (line tables and function names, all a sanitizer's stack trace
# needs) instead of -g: full debug information of the CGAL and Eigen
# templates made the instrumented compile 3.3x slower (293 s against 90 s for
# lib/src/cover/certify_exact.cc, docs/reliability.md).
sanitizer_build_type=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")
# New build trees use Ninja: it starts a target's compiles while the
# libraries it links are still compiling, where Make waits for each target in
# turn and leaves a core idle behind the slowest batch. Measured on the
# sanitize build of commit 61be700 (2 cores): 690 s against 813 s, 1.96 of
# the 2 cores busy against 1.78. A tree that already exists keeps the
# generator it was configured with (CMake refuses to switch it).
generator() {
  if [ ! -f "$1/CMakeCache.txt" ]; then echo "-GNinja"; fi
}

case "$mode" in
main|test|build)
  build=${SPHERECOVER_BUILD_DIR:-build}
  # Warnings in the project's own code fail the build (CONTRIBUTING.md, "Build and test").
  cmake -S . -B "$build" $(generator "$build") -DCMAKE_BUILD_TYPE=Release -DSPHERECOVER_WERROR=ON >/dev/null
  cmake --build "$build" -j"$(nproc)"
  case "$mode" in
    # The paper's Sec. V end to end; logs and figures go to build/paper-example
    # (the build tree is this script's own, so it is replaced on every run).
    main) "$build/apps/spherecover/spherecover" paper-example --out "$build/paper-example" --force ;;
    test) ctest --test-dir "$build" --output-on-failure -j"$(nproc)" ;;
    build) ;;
  esac
  ;;

sanitize)
  build=${SPHERECOVER_ASAN_BUILD_DIR:-build-asan}
  cmake -S . -B "$build" $(generator "$build") "${sanitizer_build_type[@]}" -DSPHERECOVER_SANITIZE=address,undefined \
        -DSPHERECOVER_WERROR=ON -DSPHERECOVER_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)"
  logs="$(cd "$build" && pwd)/sanitizer-logs"
  sanitizer_env "$logs"
  echo "run.sh sanitize: doc_commands runs the documented commands instrumented, some with smaller" \
       "workloads (doc-test 'instrumented-*' directives, each printed with its reason)"
  # The long workloads listed in tools/sanitize-skip.txt run in the test
  # stage only (each line says which instrumented tests run their code).
  skip=$(sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' tools/sanitize-skip.txt | paste -sd'|')
  echo "run.sh sanitize: not run here (tools/sanitize-skip.txt; the test stage runs them): ${skip//|/, }"
  status=0
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -E "^($skip)( +# GetParam.*)?\$" || status=$?
  check_sanitizer_logs "$logs" || status=1
  exit $status
  ;;

tsan)
  build=${SPHERECOVER_TSAN_BUILD_DIR:-build-tsan}
  # Only tests that stay out of Ceres, CGAL's GMP and glog run here: those
  # Debian libraries are not instrumented, and TSan would report races inside
  # them that it cannot see synchronised.
  cmake -S . -B "$build" $(generator "$build") "${sanitizer_build_type[@]}" -DSPHERECOVER_SANITIZE=thread \
        -DSPHERECOVER_WERROR=ON -DSPHERECOVER_BUILD_BENCH=OFF -DSPHERECOVER_BUILD_APPS=OFF >/dev/null
  # async_plans_tests for the controller's background plans
  # (AsyncPlansConcurrency: feedback laws and lattice covers, no Ceres).
  cmake --build "$build" -j"$(nproc)" --target core_tests concurrency_tests async_plans_tests
  logs="$(cd "$build" && pwd)/sanitizer-logs"
  sanitizer_env "$logs"
  status=0
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -R '^(ThreadPool|AsyncPlansConcurrency)\.' --no-tests=error || status=$?
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -L '^concurrency$' --no-tests=error || status=$?
  check_sanitizer_logs "$logs" || status=1
  exit $status
  ;;

fuzz)
  build=${SPHERECOVER_FUZZ_BUILD_DIR:-build-fuzz}
  seconds=${SPHERECOVER_FUZZ_SECONDS:-60}
  # Warnings are errors in the g++ builds (test, sanitize, tsan); clang warns
  # differently (e.g. unused inline functions), so here they stay warnings.
  cmake -S . -B "$build" $(generator "$build") -DCMAKE_CXX_COMPILER=clang++-14 "${sanitizer_build_type[@]}" \
        -DSPHERECOVER_FUZZ=ON -DBUILD_SHARED_LIBS=OFF -DSPHERECOVER_WERROR=OFF \
        -DSPHERECOVER_BUILD_TESTS=OFF -DSPHERECOVER_BUILD_BENCH=OFF -DSPHERECOVER_BUILD_APPS=OFF >/dev/null
  # SPHERECOVER_FUZZ_TARGETS picks a subset (default: all four).
  targets=${SPHERECOVER_FUZZ_TARGETS:-lattice_json nebe_sloane cover_file table_file}
  cmake --build "$build" -j"$(nproc)" --target $(for t in $targets; do echo "${t}_fuzzer"; done)
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
  status=0
  for target in $targets; do
    run="$build/fuzz-run/$target"
    # A fresh copy of the checked-in seeds: the fuzzer adds what it finds to
    # the copy, never to tests/fuzz/corpus.
    rm -rf "$run" && mkdir -p "$run/corpus" "$run/artifacts"
    cp -R "tests/fuzz/corpus/$target/." "$run/corpus/"
    dict=()
    [ -f "tests/fuzz/$target.dict" ] && dict=("-dict=tests/fuzz/$target.dict")
    echo "run.sh fuzz: $target for ${seconds} s"
    rc=0
    # A crash, an uncaught exception, a sanitizer report, a leak, an input
    # slower than 10 s or more than 2 GB of memory stops the run with an
    # artifact and a non-zero exit.
    "$build/tests/fuzz/${target}_fuzzer" "${dict[@]}" -max_total_time="$seconds" -max_len=16384 \
        -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$run/artifacts/" "$run/corpus" >"$run/log" 2>&1 || rc=$?
    tail -n 15 "$run/log"
    if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$run/artifacts")" ]; then
      status=1
      echo "run.sh fuzz: $target FAILED (exit $rc); log $run/log; artifacts:" >&2
      grep -E 'ERROR|SUMMARY|uncaught|runtime error' "$run/log" | head -n 20 >&2 || true
      for a in "$run"/artifacts/*; do
        [ -e "$a" ] || continue
        echo "---- $a ($(wc -c <"$a") bytes; reproduce: $build/tests/fuzz/${target}_fuzzer $a)" >&2
        head -c 2048 "$a" | od -c | head -n 40 >&2
      done
    fi
  done
  exit $status
  ;;
esac
