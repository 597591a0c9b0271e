# Copyright 2026 The spherecover Authors.
"""The fenced blocks of a Markdown page and their doc-test directives, for
the tests that run the docs (doc_commands_test.py runs the ```sh blocks,
python_snippets_test.py the ```python ones).

A directive is an HTML comment on the line just before a block,
``<!-- doc-test: WORD REST ; WORD REST -->``; each test says which words it
knows.
"""
import re

FENCE = re.compile(r"^```(\S*)\s*$")
DIRECTIVE = re.compile(r"^<!--\s*doc-test:\s*(.*?)\s*-->\s*$")


def fenced_blocks(path):
    """Yields (info, start, directives, lines) for each fenced block of the
    page: its info string ("sh", "python", ...), the index of its first line
    in the file (0-based, so the 1-based number of the fence line), the
    (word, rest) pairs of its directive comment, and its lines."""
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        info, start = m.group(1), i + 1
        directives = []
        d = DIRECTIVE.match(lines[i - 1]) if i > 0 else None
        if d:
            for part in d.group(1).split(" ; "):
                word, _, rest = part.strip().partition(" ")
                directives.append((word, rest.strip()))
        j = start
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        yield info, start, directives, lines[start:j]
        i = j + 1
