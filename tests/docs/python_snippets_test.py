#!/usr/bin/env python3
"""Runs every ```python block of README.md and docs/*.md, so the examples cannot rot.

Usage: python_snippets_test.py SOURCE_DIR [--list]

The package under test is the one that PYTHONPATH names (the ctest test
python_snippets gives the build tree's, build/lib/python).

The blocks of one page run in order in one namespace, as a reader who pastes
them one after another into one interpreter would run them: a later block may
use the names an earlier one defined (``sc``, ``np``, a cover). Each page runs
in its own interpreter, with matplotlib headless (MPLBACKEND=Agg), in a fresh
scratch directory, so a file that a snippet writes (``write_cover("c.json",
...)``, ``fig.savefig("cover.png")``) lands there and never in the checkout.
A page stops at its first failing block (the later ones build on it); a
traceback names the page and its line, as ``docs/python.md:42``.

An HTML comment on the line just before a block changes how it is run (the
syntax of tests/docs/doc_commands_test.py, which runs the ```sh blocks), and
the test prints every such change with its reason:

  <!-- doc-test: skip REASON -->        the block is not run (REASON says why
                                        it cannot run here, or what covers it)
  <!-- doc-test: check EXPR -->         after the block, the Python expression
                                        EXPR must be true in the page's
                                        namespace (the value that the block's
                                        comment or the prose beside it quotes)

Several directives may be given in one comment, separated by " ; ".
"""
import linecache
import os
import re
import subprocess
import sys
import tempfile
import time
import traceback

from doc_blocks import fenced_blocks


KNOWN = {"skip", "check"}
def blocks(path):
    """Yields (line number of the block's first line, directives, source) for
    each ```python block of the page."""
    for info, start, directives, body in fenced_blocks(path):
        if info == "python":
            yield start + 1, directives, "\n".join(body) + "\n"


def pages(source):
    """README.md and docs/*.md, as paths relative to source."""
    names = ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir(os.path.join(source, "docs"))
                                   if f.endswith(".md"))
    return [n for n in names if os.path.isfile(os.path.join(source, n))]


def run_page(source, rel):
    """Runs the blocks of one page in this interpreter (the child of main);
    returns the number of failed blocks (0 or 1: the page stops there)."""
    path = os.path.join(source, rel)
    namespace = {"__name__": "__main__"}
    for line, directives, code in blocks(path):
        where = f"{rel}:{line}"
        unknown = [w for w, _ in directives if w not in KNOWN]
        if unknown:
            print(f"FAIL {where}: unknown doc-test directive(s) {unknown}; known: {sorted(KNOWN)}")
            return 1
        skip = [r for w, r in directives if w == "skip"]
        if skip:
            print(f"skip {where}: {skip[0]}")
            continue
        # Blank lines in front, so that a traceback's line numbers are the
        # page's; the page's text in linecache, so that it shows the lines.
        padded = "\n" * (line - 1) + code
        linecache.cache[rel] = (len(padded), None, padded.splitlines(True), rel)
        t0 = time.time()
        try:
            exec(compile(padded, rel, "exec"), namespace)
        except BaseException:  # noqa: B902 (SystemExit from a snippet is a failure too)
            print(f"FAIL {where}: the block raised (its later blocks are not run):")
            traceback.print_exc(file=sys.stdout)
            return 1
        print(f"ok   {where}: {code.count(chr(10))} line(s) in {time.time() - t0:.2f} s")
        for expr in (r for w, r in directives if w == "check"):
            try:
                value = eval(expr, namespace)
            except BaseException:  # noqa: B902
                print(f"FAIL {where}: check '{expr}' raised:")
                traceback.print_exc(file=sys.stdout)
                return 1
            if not value:
                print(f"FAIL {where}: check '{expr}' is false")
                return 1
            print(f"ok   {where}: check '{expr}'")
    return 0


def main():
    if len(sys.argv) >= 4 and sys.argv[2] == "--run-page":
        # Child: one page, in the scratch directory main made its cwd.
        return 1 if run_page(os.path.abspath(sys.argv[1]), sys.argv[3]) else 0
    source = os.path.abspath(sys.argv[1])
    listing = "--list" in sys.argv[2:]
    failures, ran, skipped = [], 0, 0
    for rel in pages(source):
        found = list(blocks(os.path.join(source, rel)))
        if not found:
            continue
        if listing:
            for line, directives, code in found:
                notes = "; ".join(f"{w} {r}" for w, r in directives)
                print(f"{rel}:{line}: {code.count(chr(10))} line(s)" + (f" ({notes})" if notes else ""))
            continue
        # The scratch directory is removed after a page that passed and kept
        # after one that failed, for a look at what the snippets wrote.
        scratch = tempfile.mkdtemp(prefix="python-snippets-")
        # No __pycache__ from a module a snippet imports; matplotlib headless.
        env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
        # A relative PYTHONPATH (build/lib/python, as the page says) is the
        # checkout's, not the scratch directory's.
        if env.get("PYTHONPATH"):
            env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in env["PYTHONPATH"].split(os.pathsep) if p)
        t0 = time.time()
        proc = subprocess.run([sys.executable, os.path.abspath(__file__), source, "--run-page", rel],
                              cwd=scratch, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print(proc.stdout, end="")
        ran += len(re.findall(r"^ok   .*: \d+ line\(s\) in ", proc.stdout, re.M))
        skipped += len(re.findall(r"^skip ", proc.stdout, re.M))
        print(f"{'ok  ' if proc.returncode == 0 else 'FAIL'} {rel}: {len(found)} block(s), exit"
              f" {proc.returncode} in {time.time() - t0:.1f} s")
        if proc.returncode == 0:
            subprocess.run(["rm", "-rf", scratch], check=False)
        else:
            failures.append(rel)
            print(f"     its scratch directory is kept: {scratch}")
    print(f"python_snippets: {ran} block(s) run, {skipped} skipped with a reason, {len(failures)} page(s) failed")
    if not listing and ran == 0:
        print("python_snippets: FAIL: no ```python block found (a wrong SOURCE_DIR?)")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
