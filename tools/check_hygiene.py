#!/usr/bin/env python3
"""Keeps history out of the code and the user documentation.

Commit hashes and before/after timing diaries belong in commit messages and
CHANGELOG.md; references to files outside the repository cannot be followed
from a clone. This scans the tracked sources and docs (not CHANGELOG.md, not
tests/, whose data may hold made-up hashes) and prints FILE:LINE: what for
every finding; exit 1 if there is one. It also checks that every relative
link of the Markdown files leads to a tracked file, and that README.md stays
at most 200 lines (the rest belongs in docs/).

usage: check_hygiene.py REPO_ROOT
"""
import os
import re
import subprocess
import sys

SCANNED = ("lib/", "pipeline/", "python/", "bench/", "tools/", "configs/", "docs/", "examples/", "tables/SCHEMA.md",
           "README.md", "CMakeLists.txt", "Makefile", "cmake/")
TEXT_SUFFIXES = (".h", ".cpp", ".py", ".sh", ".md", ".yaml", ".txt", ".cmake", ".in", "Makefile", ".cff")

HEX = re.compile(r"(?<![0-9A-Za-z_.\-])[0-9a-f]{7,40}(?![0-9A-Za-z_])")
TIME = r"(?:ns|us|µs|ms|s|sec|min|h|cycles|k cycles)"
NUM = r"\d+(?:\.\d+)?(?:e-?\d+)?"
DIARY = re.compile(rf"(?<![\w.]){NUM}\s*{TIME}?\s*(?:->|→)\s*{NUM}\s*{TIME}\b|(?<![\w.]){NUM}\s*{TIME}\s*(?:->|→)\s*{NUM}")
OUTSIDE = re.compile(r"\.\./shared|SPEC\.md|\bSPEC\s*(?:§\s*)?\d|\bSPEC section")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
README_MAX_LINES = 200


def is_hash(token: str) -> bool:
    return any(c.isdigit() for c in token) and any(c in "abcdef" for c in token)


def findings(path: str, text: str):
    for n, line in enumerate(text.splitlines(), 1):
        for m in HEX.finditer(line):
            if is_hash(m.group(0)):
                yield n, f"commit hash {m.group(0)!r}"
        m = DIARY.search(line)
        if m:
            yield n, f"timing diary {m.group(0)!r}"
        m = OUTSIDE.search(line)
        if m:
            yield n, f"reference outside the repository {m.group(0)!r}"


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    root = sys.argv[1]
    files = subprocess.run(["git", "-C", root, "ls-files", *SCANNED], check=True, capture_output=True,
                           text=True).stdout.split()
    bad = 0
    tracked = set(subprocess.run(["git", "-C", root, "ls-files"], check=True, capture_output=True,
                                 text=True).stdout.split())
    tracked_dirs = set()
    for t in tracked:
        d = os.path.dirname(t)
        while d and d not in tracked_dirs:
            tracked_dirs.add(d)
            d = os.path.dirname(d)
    for f in files:
        if f.endswith(".md"):
            with open(f"{root}/{f}", encoding="utf-8") as fh:
                for n, line in enumerate(fh, 1):
                    for m in LINK.finditer(line):
                        target = m.group(1)
                        if re.match(r"[a-z]+:", target):
                            continue  # a URL
                        path = os.path.normpath(os.path.join(os.path.dirname(f), target))
                        if path not in tracked and path.rstrip("/") not in tracked_dirs:
                            print(f"{f}:{n}: link to {target!r}, which is not a tracked file or folder")
                            bad += 1
    with open(f"{root}/README.md", encoding="utf-8") as fh:
        readme_lines = sum(1 for _ in fh)
    if readme_lines > README_MAX_LINES:
        print(f"README.md: {readme_lines} lines, more than {README_MAX_LINES}: move the rest into docs/")
        bad += 1
    for f in files:
        if not f.endswith(TEXT_SUFFIXES) or f == "tools/check_hygiene.py":
            continue
        with open(f"{root}/{f}", encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        for n, what in findings(f, text):
            print(f"{f}:{n}: {what}")
            bad += 1
    if bad:
        print(f"check_hygiene: {bad} finding(s) (history goes in commit messages and CHANGELOG.md, details in docs/)", file=sys.stderr)
        return 1
    print(f"check_hygiene: {len(files)} files clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
