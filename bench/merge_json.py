#!/usr/bin/env python3
"""Joins the last JSON line of each bench log into one JSON line (make bench).
usage: merge_json.py LOG..."""
import json
import sys

merged = {}
for path in sys.argv[1:]:
    with open(path) as f:
        lines = [line for line in f if line.startswith("{")]
    if not lines:
        sys.exit(f"merge_json.py: {path}: no JSON line (did the bench fail?)")
    merged.update(json.loads(lines[-1]))
print(json.dumps(merged))
