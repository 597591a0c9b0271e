#!/usr/bin/env python3
"""Runs every shell command in README.md and docs/*.md, so the documentation cannot rot.

Usage: doc_commands_test.py SOURCE_DIR BUILD_DIR [--list] [--instrumented [--preload LIB]]

Every line of a fenced block whose info string is ``sh`` is a command (a
trailing backslash continues it; a line that is only a comment is skipped).
Each runs with bash in a scratch directory that looks like a checkout whose
build tree is BUILD_DIR (``build``, ``data``, ``docs``, ``examples``,
``tools`` and ``lib`` are symbolic links), and must exit with status 0.
Commands in one block run in order in the same directory, so a block may
write a file (``--out cover.json``) that a later line reads.

An HTML comment on the line just before a block changes how it is run, and
the test prints every such change with its reason:

  <!-- doc-test: skip REASON -->        the block is not run (REASON says
                                        which test covers it instead, or why
                                        it cannot run here: a cluster)
  <!-- doc-test: append ARGS -->        each option of ARGS is appended to
                                        every command of the block that does
                                        not already give it (a smaller
                                        workload: fewer Monte-Carlo runs)
  <!-- doc-test: setup COMMAND -->      COMMAND runs first (a file that the
                                        block expects the user to have)
  <!-- doc-test: expect CODE -->        the commands must exit with CODE
  <!-- doc-test: output TEXT -->        the block's output (all its commands'
                                        stdout and stderr) must contain TEXT,
                                        the number that the prose beside the
                                        block quotes; not checked where
                                        instrumented-set changed the command

Several directives may be given in one comment, separated by " ; ".

With --instrumented (the sanitize stage: BUILD_DIR is built with
AddressSanitizer and UndefinedBehaviorSanitizer, and 10 to 25 times slower)
four more directives apply, each printed with its reason when it does:

  <!-- doc-test: instrumented-skip REASON -->  the block is not run here
                                        (REASON says what covers it)
  <!-- doc-test: instrumented-set ARGS -->  each option of ARGS is given
                                        its value in every command, replacing
                                        the documented one (fewer runs)
  <!-- doc-test: instrumented-python -->  the block runs Debian's
                                        uninstrumented python3 on the
                                        instrumented extension: the ASan
                                        runtime (and libstdc++) given by
                                        --preload goes in
                                        LD_PRELOAD, and leak checking is off
                                        (CPython does not free its own
                                        allocations at exit)
  <!-- doc-test: instrumented-no-leaks REASON -->  leak checking is off for
                                        the block (ASan's other checks stay)
"""
import os
import re
import subprocess
import sys
import tempfile
import time

from doc_blocks import fenced_blocks

KNOWN = {"skip", "append", "setup", "expect", "output", "instrumented-skip", "instrumented-set",
         "instrumented-python", "instrumented-no-leaks"}
def blocks(path):
    """Yields (line number, directives, commands) for each ```sh block."""
    for info, start, directives, body in fenced_blocks(path):
        if info == "sh":
            commands, current = [], ""
            for raw in body:
                line = raw.rstrip()
                if current:
                    current += "\n" + line
                elif not line.strip() or line.strip().startswith("#"):
                    continue
                else:
                    current = line
                if current.endswith("\\"):
                    continue
                commands.append(current)
                current = ""
            if current:
                commands.append(current)
            yield start, directives, commands


def strip_comment(command):
    """The command without a trailing '# comment' (outside quotes)."""
    quote = None
    for k, ch in enumerate(command):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (k == 0 or command[k - 1] in " \t"):
            return command[:k].rstrip()
    return command


def options_of(args):
    """'--runs 3 --x=1 --flag' as [['--runs', '3'], ['--x=1'], ['--flag']]."""
    options, current = [], []
    for token in args.split():
        if token.startswith("--") and current:
            options.append(current)
            current = []
        current.append(token)
    if current:
        options.append(current)
    return options


def with_options(command, args):
    """command plus each option of args ('--runs 3 --x=1') that it lacks."""
    added = []
    for option in options_of(args):
        name = option[0].split("=")[0]
        if not re.search(r"(^|\s)" + re.escape(name) + r"(=|\s|$)", command):
            added += option
    return (command + " " + " ".join(added)).rstrip(), " ".join(added)


def with_values(command, args):
    """command with each option of args given its value ('--runs 2'), replacing
    the value the command gives it, or appended if it gives none."""
    changed = []
    for option in options_of(args):
        name = option[0].split("=")[0]
        pattern = re.compile(r"(^|\s)" + re.escape(name) + r"(=\S*|\s+(?!--)\S+)?(?=\s|$)")
        if pattern.search(command):
            command = pattern.sub(lambda m: m.group(1) + " ".join(option), command, count=1)
        else:
            command += " " + " ".join(option)
        changed += option
    return command, " ".join(changed)


def without_leak_checks(env, preload):
    """env for one command of an instrumented run that has no leak checking,
    with preload (the ASan runtime) in LD_PRELOAD if given."""
    env = dict(env)
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
    if preload:
        env["LD_PRELOAD"] = preload
    return env


def main():
    source, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    listing = "--list" in sys.argv[3:]
    instrumented = "--instrumented" in sys.argv[3:]
    preload = None
    if "--preload" in sys.argv[3:]:
        k = sys.argv.index("--preload")
        # One argument: the libraries, separated by spaces (as LD_PRELOAD takes them).
        libs = sys.argv[k + 1].split() if k + 1 < len(sys.argv) else []
        if not libs or not all(os.path.isfile(lib) for lib in libs):
            print(f"doc_commands: --preload needs existing libraries, got {sys.argv[k + 1:k + 2]}")
            return 2
        preload = sys.argv[k + 1]
    files = [os.path.join(source, "README.md")] + sorted(
        os.path.join(source, "docs", f) for f in os.listdir(os.path.join(source, "docs"))
        if f.endswith(".md"))
    failures, ran, skipped = [], 0, 0
    scratch_root = tempfile.mkdtemp(prefix="doc-commands-", dir=build)
    for path in files:
        rel = os.path.relpath(path, source)
        for n, (line, directives, commands) in enumerate(blocks(path)):
            where = f"{rel}:{line}"
            if not commands:
                continue
            skip = [r for w, r in directives if w == "skip"]
            if instrumented and not skip:
                skip = [f"instrumented build: {r}" for w, r in directives if w == "instrumented-skip"]
            if skip:
                skipped += len(commands)
                print(f"skip {where}: {len(commands)} command(s): {skip[0]}")
                continue
            unknown = [w for w, _ in directives if w not in KNOWN]
            if unknown:
                failures.append(where)
                print(f"FAIL {where}: unknown doc-test directive(s) {unknown}; known: {sorted(KNOWN)}")
                continue
            append = " ".join(r for w, r in directives if w == "append")
            values = " ".join(r for w, r in directives if w == "instrumented-set") if instrumented else ""
            python = instrumented and any(w == "instrumented-python" for w, _ in directives)
            no_leaks = [r for w, r in directives if w == "instrumented-no-leaks"] if instrumented else []
            if python and not preload and not listing:
                failures.append(where)
                print(f"FAIL {where}: an instrumented-python block needs --preload LIB (the ASan runtime)")
                continue
            if python:
                print(f"note {where}: instrumented build: python3 is not instrumented; LD_PRELOAD={preload},"
                      " leak checking off (CPython's own allocations)")
            elif no_leaks:
                print(f"note {where}: instrumented build: leak checking off: {no_leaks[0]}")
            setup = [r for w, r in directives if w == "setup"]
            expect = int(next((r for w, r in directives if w == "expect"), "0"))
            if listing:
                for c in commands:
                    command, _ = with_options(strip_comment(c), append)
                    if values:
                        command, _ = with_values(command, values)
                    print(f"{where}: {command}")
                continue
            outputs = [r for w, r in directives if w == "output"]
            block_output, values_changed = "", False
            cwd = os.path.join(scratch_root, f"{os.path.basename(path)}-{n}")
            os.makedirs(cwd)
            os.symlink(build, os.path.join(cwd, "build"))
            for d in ("data", "docs", "examples", "tools", "lib", "tests"):
                os.symlink(os.path.join(source, d), os.path.join(cwd, d))
            for s in setup:
                print(f"setup {where}: {s}")
                subprocess.run(["bash", "-c", s], cwd=cwd, check=True)
            for c in commands:
                command, added = with_options(strip_comment(c), append)
                if values:
                    command, set_here = with_values(command, values)
                    values_changed = values_changed or bool(set_here)
                    added = "; ".join(x for x in (added, "instrumented build: " + set_here) if x)
                t0 = time.time()
                # No __pycache__ in the source tree from a documented python run.
                # Open MPI refuses to start as root (CI runs as root) unless told.
                env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", OMPI_ALLOW_RUN_AS_ROOT="1",
                           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
                if python or no_leaks:
                    env = without_leak_checks(env, preload if python else None)
                proc = subprocess.run(["bash", "-c", command], cwd=cwd, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True, env=env)
                ran += 1
                ok = proc.returncode == expect
                note = f" (appended: {added})" if added else ""
                print(f"{'ok  ' if ok else 'FAIL'} {where}: {command} -> exit {proc.returncode}"
                      f" in {time.time() - t0:.1f} s{note}")
                block_output += proc.stdout
                if not ok:
                    failures.append(where)
                    print("\n".join("    " + l for l in proc.stdout.splitlines()[-30:]))
            for text in outputs:
                if values_changed:
                    print(f"note {where}: instrumented build: output '{text}' not checked (values changed)")
                elif text in block_output:
                    print(f"ok   {where}: the output contains '{text}'")
                else:
                    failures.append(where)
                    print(f"FAIL {where}: the output does not contain '{text}' (the prose quotes it):")
                    print("\n".join("    " + l for l in block_output.splitlines()[-30:]))
    print(f"doc_commands: {ran} run, {skipped} skipped with a reason, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
