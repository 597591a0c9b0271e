#!/usr/bin/python3
"""The side-by-side tables of docs/covers.md from a covering table.

Usage: side_by_side.py TABLE.json DIMS RATIOS
  DIMS   a range "3-14" (rows missing from the file print "-")
  RATIOS comma-separated, e.g. 1.02,1.05,1.1,1.158,1.25,1.5,2

Prints two Markdown tables. The first: per (n, R/eps) the fewest certified
count (`n_best`) and where it comes from (`simplex`, `cross`, `D<n>`, `E6`, `E6*`, `E7`,
`E7*`, `E8`, `K12`, `BW16`, `Leech-891`, `Leech-552`, `Leech-4600`, `Leech`:
shell covers, `+c` with a central ball; `refined`: the exactly certified
refinement of 2-D and 3-D; `lattice`: a lattice clip), then, unless a lattice
wins, the best lattice clip's count after the slash (the smallest exact count
of the centred, optimised and fewest-lattice covers, else the smallest
estimate, marked ~). The second: the volume bound (R/eps)^n and the
Coxeter-Few-Rogers estimate tau_n (R/eps)^n. Computes nothing that is not in
the file.
"""
import json
import sys


def fmt(v, exact):
    s = "{:,}".format(v).replace(",", " ") if v < 10**6 else "%.3g" % v
    return s if exact else "~" + s


def source(row):
    """What n_best comes from, in the table's words."""
    m = row["n_best_method"].rsplit("): ", 1)[-1]
    if m.startswith("lattice:"):
        return "lattice"
    if m == "refined":
        return "refined"
    code = m[len("shell:"):]
    centre = code.endswith("+centre")
    code = code[:-len("+centre")] if centre else code
    code = {"simplex": "simplex", "cross-polytope": "cross"}.get(code, code.replace("-roots", "").replace("-min", ""))
    return code + ("+c" if centre else "")


def best_lattice(row):
    counts = [(row[k], row[k + "_exact"]) for k in ("n_centered", "n_optimized", "n_fewest")
              if row.get(k) is not None]
    exact = [v for v, e in counts if e]
    if exact:
        return fmt(min(exact), True)
    return fmt(min(v for v, _ in counts), False)


def main(path, dims, ratios):
    rows = json.load(open(path))["rows"]
    lo, hi = (int(x) for x in dims.split("-"))
    rs = [float(x) for x in ratios.split(",")]
    by = {(r["dim"], r["ratio"]): r for r in rows}
    head = "| n | " + " | ".join("%g" % r for r in rs) + " |"
    rule = "|---|" + "---|" * len(rs)
    print(head)
    print(rule)
    for n in range(lo, hi + 1):
        cells = []
        for q in rs:
            r = by.get((n, q))
            if r is None or r.get("n_best") is None:
                cells.append("-")
                continue
            s = source(r)
            cell = fmt(r["n_best"], r["n_best_exact"]) + " " + s
            if s != "lattice":
                cell += " / " + best_lattice(r)
            cells.append(cell)
        print("| %d | %s |" % (n, " | ".join(cells)))
    print()
    print(head)
    print(rule)
    for n in range(lo, hi + 1):
        cells = []
        for q in rs:
            r = by.get((n, q))
            cells.append("-" if r is None else "%.3g / %.3g" % (r["volume_bound"], r["cfr_bound"]))
        print("| %d | %s |" % (n, " | ".join(cells)))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3])
