#!/usr/bin/python3
"""Markdown tables for docs/study.md from a `spherecover study --out DIR` run.

Usage: tables.py DIR/study.json [a:m,a:m,...]
The optional list restricts the grid columns to those (L delta, mu/(L eps))
points (docs/study.md shows four of them; the CSV files have all).
Prints: the counts N per (n, R*/eps) with the CFR excess, the budget tables
(r_B and the smallest R*/(mu/L) per L delta, and one line per n at a = 0.1), and the measured timings with
the horizon fits. Computes nothing that is not in the file, except the
"fits" comparisons horizon_seconds <= delta_seconds.
"""
import json
import math
import sys


def count(v, exact, sat=False):
    if v is None:
        return "-"
    if sat:
        return "> 9.2e18"
    s = "%d" % v if v < 10**7 else "%.3g" % v
    return s if exact else "~" + s


def other(r):
    """' (D5*)' when the row's n_centers comes from another lattice than
    best_covering(n), the row's "lattice" (the table's n_fewest)."""
    if r is None:
        return ""
    lat = r.get("n_centers_lattice") or r["lattice"]
    return "" if lat == r["lattice"] else " (%s)" % lat


def approx(b):
    """'~' when a budget row's r_B rests on an estimated count: a lattice
    r_B that is not exact. A shell r_B is the exact reach of a design of at
    most B centres, a refined one that of B refined balls certified exactly
    (the bracket above either may still rest on an estimate)."""
    return "" if b["exact"] or b.get("from") in ("shell", "refined") else "~"


def cover(b):
    """What reaches a budget row's r_B: its lattice, "shell:CODE" or "refined"."""
    if b.get("from") == "shell":
        return "shell:" + b["shell_code"]
    return "refined" if b.get("from") == "refined" else b["lattice"]


def num(x, d=4):
    return "-" if x is None else ("%." + str(d) + "g") % x


def main(path, only=None):
    meta = json.load(open(path))
    rows = meta["rows"]
    # With rows at the one-sided rate (spherecover study --one-sided-rate),
    # the grid's points are the rows that name their one-sided counterpart;
    # the counterparts' own points are listed through them.
    one_sided = any("one_sided" in r for r in rows)
    points = sorted({(r["l_delta"], r["mu_ratio"]) for r in rows if "one_sided" in r or not one_sided})
    if only:
        want = [tuple(float(v) for v in p.split(":")) for p in only.split(",")]
        points = [p for p in points if p in want]
    dims = sorted({r["dim"] for r in rows})
    by = {(r["dim"], r["l_delta"], r["mu_ratio"]): r for r in rows}

    print("### N per horizon (the fewest certified: centred / optimised / fewest lattice / shell / "
          "refined in 2-D to 4-D; ~ estimate; (X): from lattice or shell code X, not best_covering(n))\n")
    head = ["n", "lattice"] + ["a=%g, m=%g (r=%.4g)" % (a, m, by[(dims[0], a, m)]["ratio"]) for a, m in points]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for n in dims:
        cells = [str(n), by[(n,) + points[0]]["lattice"]]
        for p in points:
            r = by.get((n,) + p)
            cells.append("-" if r is None else count(r["n_centers"], r["exact"], r.get("n_centers_saturated"))
                         + other(r))
        print("| " + " | ".join(cells) + " |")

    print("\n### N / CFR bound tau_n r^n (exact counts only)\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for n in dims:
        cells = [str(n), by[(n,) + points[0]]["lattice"]]
        for p in points:
            r = by.get((n,) + p)
            cells.append("-" if r is None or not r["exact"] else "%.2f" % r["cfr_excess"] + other(r))
        print("| " + " | ".join(cells) + " |")

    print("\n### Steady bound R*/eps against the uncovered tube after k horizons\n")
    print("| a = L delta | m = mu/(L eps) | R*/eps | uncovered after k = %d |" % rows[0]["horizons"])
    print("|---|---|---|---|")
    for a, m in points:
        r = by[(dims[0], a, m)]
        print("| %g | %g | %.4g | %.4g |" % (a, m, r["steady_bound"], r["uncovered_bound_after_k"]))

    budgets = meta["budgets"]
    if budgets:
        ls = [p["l_delta"] for p in budgets[0]["by_l_delta"]]
        print("\n### Budgets: r_B and the smallest R*/(mu/L) per L delta (- unreachable)\n")
        h = ["n", "B", "cover", "r_B", "N(r_B)", "lattice r_B"] + ["a=%g" % a for a in ls]
        print("| " + " | ".join(h) + " |")
        print("|" + "---|" * len(h))
        for b in budgets:
            c = [str(b["dim"]), str(b["budget"]), cover(b),
                 approx(b) + "%.4g" % b["max_ratio"],
                 count(b["count_at_max_ratio"], approx(b) == ""),
                 "%.4g (%s)" % (b.get("lattice_max_ratio", b["max_ratio"]), b["lattice"])]
            c += [num(p["min_steady_bound_over_mu_L"]) for p in b["by_l_delta"]]
            print("| " + " | ".join(c) + " |")

        # The same, one line per n, at a = 0.1 and at the smallest a of the
        # run (docs/study.md's tables); the cover in parentheses when it is
        # not best_covering(n).
        bs = sorted({b["budget"] for b in budgets})
        bb = {(b["dim"], b["budget"]): b for b in budgets}
        for a in sorted({0.1 if 0.1 in ls else ls[0], min(ls)}, reverse=True):
            print("\n### Budgets at a = L delta = %g: r_B and the smallest R*/(mu/L) (floor e^a - 1 = %.3g)\n"
                  % (a, math.expm1(a)))
            h = ["n", "lattice"] + ["B = %d: r_B, R*/(mu/L)" % b for b in bs]
            print("| " + " | ".join(h) + " |")
            print("|" + "---|" * len(h))
            for n in dims:
                best = by[(n,) + points[0]]["lattice"]
                c = [str(n), best]
                for B in bs:
                    b = bb.get((n, B))
                    if b is None:
                        c.append("-")
                        continue
                    at = next(p for p in b["by_l_delta"] if p["l_delta"] == a)
                    c.append("%s%.4g, %s%s" % (approx(b), b["max_ratio"],
                                               num(at["min_steady_bound_over_mu_L"], 3),
                                               "" if cover(b) == best else " (%s)" % cover(b)))
                print("| " + " | ".join(c) + " |")

    if one_sided:
        rho = next(r["one_sided"]["rate_ratio"] for r in rows if "one_sided" in r)
        print("\n### N at the rate L and at the one-sided rate l = %g L (N(L) / N(l); ~ estimate)\n" % rho)
        head = ["n"] + ["a=%g, m=%g: r=%.4g / %.4g" % (a, m, by[(dims[0], a, m)]["ratio"],
                                                        by[(dims[0], a, m)]["one_sided"]["ratio"])
                        for a, m in points]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for n in dims:
            cells = [str(n)]
            for p in points:
                r = by.get((n,) + p)
                if r is None or "one_sided" not in r:
                    cells.append("-")
                    continue
                o = r["one_sided"]
                cells.append("%s / %s" % (count(r["n_centers"], r["exact"], r.get("n_centers_saturated")),
                                          count(o["n_centers"], o["exact"])))
            print("| " + " | ".join(cells) + " |")
        if budgets:
            bs = sorted({b["budget"] for b in budgets})
            bb = {(b["dim"], b["budget"]): b for b in budgets}
            a = 0.1 if 0.1 in ls else ls[0]
            print("\n### Budgets at a = L delta = %g: the smallest R*/(mu/L) at the rate L and at l = %g L "
                  "(- unreachable)\n" % (a, rho))
            h = ["n"] + ["B = %d: L / l" % b for b in bs]
            print("| " + " | ".join(h) + " |")
            print("|" + "---|" * len(h))
            for n in dims:
                c = [str(n)]
                for B in bs:
                    b = bb.get((n, B))
                    if b is None:
                        c.append("-")
                        continue
                    at = next(p for p in b["by_l_delta"] if p["l_delta"] == a)
                    c.append("%s / %s" % (num(at["min_steady_bound_over_mu_L"], 3),
                                          num(at.get("min_steady_bound_one_sided_over_mu_L"), 3)))
                print("| " + " | ".join(c) + " |")

    tim = meta["timings"]
    if tim:
        cores = sorted({p["cores"] for t in tim for p in t["timed_budgets"]})
        bs = sorted({p["budget"] for t in tim for p in t["timed_budgets"]})
        print("\n### Measured policy times (this machine) and the timed optimum R*_min/(mu/L)\n")
        h = ["n", "OCP median [ms]", "OCP min-max [ms]", "feedback [ms]"] + \
            ["B=%d @%d" % (b, c) for c in cores for b in bs]
        print("| " + " | ".join(h) + " |")
        print("|" + "---|" * len(h))
        for t in tim:
            c = [str(t["dim"]), "%.3g" % (1e3 * t["ocp_seconds"]),
                 "%.3g-%.3g" % (1e3 * t["ocp_min_seconds"], 1e3 * t["ocp_max_seconds"]),
                 "%.3g" % (1e3 * t["feedback_seconds"])]
            m = {(p["cores"], p["budget"]): p for p in t["timed_budgets"]}
            for cc in cores:
                for b in bs:
                    p = m.get((cc, b))
                    c.append("-" if p is None else num(p["min_steady_bound_over_mu_L"], 3))
            print("| " + " | ".join(c) + " |")

        print("\n### Does a horizon's precomputation fit inside delta = L delta / L (L = 1)?\n")
        h = ["n"] + ["a=%g, m=%g" % p for p in points]
        print("| " + " | ".join(h) + " |")
        print("|" + "---|" * len(h))
        for n in dims:
            c = [str(n)]
            for p in points:
                r = by.get((n,) + p)
                if r is None or r.get("horizon_seconds") is None:
                    c.append("-")
                    continue
                f1 = r["horizon_seconds"] <= r["delta_seconds"]
                f2 = r["horizon_at_cores_seconds"] <= r["delta_seconds"]
                c.append("%s/%s" % ("yes" if f1 else "no", "yes" if f2 else "no"))
            print("| " + " | ".join(c) + " |")
        print("\n(yes/no: on %d local cores / on %d cores)" % (meta["local_cores"], meta["cores"]))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
