#!/usr/bin/env python3
"""Joins the last JSON line of each bench log into one JSON line (make bench).

usage: merge_json.py [--out-dir DIR] LOG...

Prints the joined line. With --out-dir, also writes DIR/bench.json (the same
figures with the machine, date and commit) and DIR/benchmarks.md (a table of
them with their units and meaning, docs/benchmarks.md explains each).
"""
import datetime
import json
import os
import subprocess
import sys

# key: (unit, meaning). The figures' definitions are in docs/benchmarks.md.
FIGURES = {
    "speedup_n600": ("x", "reference / fast time per exact bound pair, rect1 at ~600 points"),
    "speedup_n2500": ("x", "the same at ~2500 points"),
    "speedup_fraction_n600": ("x", "reference / fast, fraction 0.5, ~600 points"),
    "fraction_over_exact": ("x", "fast: fraction 0.5 time / exact time on the same points"),
    "growth_4n": ("x", "fast: time at 4N points / time at N"),
    "mit_sweep_seconds": ("s", "the MIT protocol's 330 x 201 point solves, all threads"),
    "evals_per_bound": ("LPs", "LP evaluations per bound end in that sweep"),
    "mit_certified_sweep_seconds": ("s", "the certified MIT table sweep (0 with --quick: skipped)"),
    "fourier_eval_ns": ("ns", "one Fourier fit evaluation"),
    "online_curve_ms_exact": ("ms", "a 201-rho online curve, exact"),
    "online_curve_ms_fraction": ("ms", "a 201-rho online curve, fraction 0.5"),
    "outer_over_inner_sweep": ("x", "outer-cell sweep time / inner sweep time, one acrylic contact"),
    "inner_cells_seconds": ("s", "that inner sweep: point solves and certified cells, exact + fraction 0.25, 1 thread"),
    "outer_cells_seconds": ("s", "that outer-cell sweep, exact + fraction 0.25, 1 thread"),
    "propagate_100_us": ("us", "certified propagation along a 100-segment path, median of 160 paths"),
    "propagate_100_us_max": ("us", "the same, slowest path"),
    "propagate_fits_100_us": ("us", "propagation of the fits (Dormand-Prince), median"),
    "pieces_per_path": ("-", "linear pieces the exact flow walks per path"),
    "rk_steps_per_path": ("-", "Dormand-Prince steps per path"),
    "not_contained": ("paths", "of 160, fits propagated at the default tolerance not containing the 1e-12 solution"),
    "widening_rad": ("rad", "largest widening of those intervals over the 1e-12 solution"),
    "plan_contact_ms": ("ms", "one DDP solve (one contact, one Dubins radius), median"),
    "plan_contact_3radii_ms": ("ms", "one contact, three radii"),
    "plan_all_ms": ("ms", "all 8 contacts, one thread"),
    "plan_all_parallel_ms": ("ms", "all 8 contacts, all threads"),
    "python_overhead_us": ("us", "one Curves.upper call on a float from Python"),
    "python_curve_ms_exact": ("ms", "Object.bounds over 201 rho from Python, exact"),
}


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=40"], capture_output=True,
                                text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "unknown"
    return {"cpu": cpu, "cores": os.cpu_count(), "date": datetime.datetime.now(datetime.timezone.utc).isoformat(
        timespec="seconds"), "commit": commit}


def main():
    args = sys.argv[1:]
    out_dir = None
    if args[:1] == ["--out-dir"]:
        if len(args) < 2:
            sys.exit("merge_json.py: --out-dir needs a directory")
        out_dir, args = args[1], args[2:]
    if not args:
        sys.exit(__doc__.strip().splitlines()[2])
    merged = {}
    for path in args:
        with open(path) as f:
            lines = [line for line in f if line.startswith("{")]
        if not lines:
            sys.exit(f"merge_json.py: {path}: no JSON line (did the bench fail?)")
        merged.update(json.loads(lines[-1]))
    print(json.dumps(merged))
    if out_dir is None:
        return
    os.makedirs(out_dir, exist_ok=True)
    info = machine()
    with open(os.path.join(out_dir, "bench.json.tmp"), "w") as f:
        json.dump({"machine": info, "figures": merged}, f, indent=1)
    os.replace(os.path.join(out_dir, "bench.json.tmp"), os.path.join(out_dir, "bench.json"))
    rows = [f"| `{k}` | {v} | {FIGURES.get(k, ('?', 'undocumented: add it to bench/merge_json.py'))[0]} | "
            f"{FIGURES.get(k, ('?', 'undocumented: add it to bench/merge_json.py'))[1]} |" for k, v in merged.items()]
    text = (f"# Benchmarks (written by make bench)\n\n{info['date']}, {info['cores']} cores, {info['cpu']}, "
            f"commit {info['commit']}.\n\n| figure | value | unit | what |\n|---|---:|---|---|\n" + "\n".join(rows) + "\n")
    with open(os.path.join(out_dir, "benchmarks.md.tmp"), "w") as f:
        f.write(text)
    os.replace(os.path.join(out_dir, "benchmarks.md.tmp"), os.path.join(out_dir, "benchmarks.md"))
    undocumented = [k for k in merged if k not in FIGURES]
    if undocumented:
        sys.exit(f"merge_json.py: figures without a unit and meaning: {', '.join(undocumented)}")


if __name__ == "__main__":
    main()
