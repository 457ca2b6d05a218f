#!/usr/bin/env python3
"""How tight a table's guaranteed curves are, at its own samples (make report).

usage: tightness.py [-o OUT.md] TABLE.h5 ...

Per table and class, over every feasible sample of every (object, contact):
the certified gap (certified_upper - omega_hi and omega_lo - certified_lower,
the curve the propagation integrates: min(fit, cell envelope)) and the fit
gap (upper - omega_hi, omega_lo - lower), rad/m, median and 95th percentile,
over all rho and at |rho| < 0.2 (near the stable equilibrium). Every gap is
>= 0 on a sound table; a negative one is reported as an error (exit 1).
Reads with tools/read_table.py, so every loader check runs first.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_table import Table, TableError  # noqa: E402

NEAR = 0.2  # rad


def gaps(table):
    out = {}
    for name, obj in table.entries.items():
        for contact in obj["contacts"]:
            for key, c in contact["classes"].items():
                if c.upper is None:
                    continue
                ok = c.feasible
                rho, hi, lo = c.rho[ok], c.omega_hi[ok], c.omega_lo[ok]
                cert = np.concatenate([c.certified_upper(rho) - hi, lo - c.certified_lower(rho)])
                fit = np.concatenate([c.upper(rho) - hi, lo - c.lower(rho)])
                near = np.concatenate([np.abs(rho) < NEAR] * 2)
                entry = out.setdefault(key, {"cert": [], "fit": [], "near": []})
                entry["cert"].append(cert)
                entry["fit"].append(fit)
                entry["near"].append(near)
    return {k: {n: np.concatenate(v) for n, v in e.items()} for k, e in out.items()}


def stat(x):
    if x.size == 0:
        return "n/a"
    return f"{np.median(x):.3g} / {np.percentile(x, 95):.3g}"


def main(argv):
    out_path = None
    if argv[:1] == ["-o"]:
        if len(argv) < 2:
            sys.exit("tightness.py: -o needs a file")
        out_path, argv = argv[1], argv[2:]
    if not argv:
        sys.exit("usage: tightness.py [-o OUT.md] TABLE.h5 ...")
    lines = ["# Tightness of the shipped curves (tools/tightness.py)", "",
             "Gaps to the table's samples, rad/m, median / 95th percentile over both ends of every feasible "
             "sample; certified = min(fit, cell envelope), what the propagation integrates.", "",
             "| table | class | samples | certified | certified, abs(rho) < 0.2 | fits | fits, abs(rho) < 0.2 |",
             "|---|---|---:|---|---|---|---|"]
    status = 0
    for path in argv:
        try:
            t = Table(path)
        except TableError as e:
            print(f"tightness.py: {e}", file=sys.stderr)
            return 1
        for key, g in sorted(gaps(t).items()):
            worst = min(g["cert"].min(initial=0.0), g["fit"].min(initial=0.0))
            if worst < -1e-6:
                print(f"tightness.py: {path}: {key}: a guaranteed curve is {-worst:.3g} rad/m inside a sample",
                      file=sys.stderr)
                status = 1
            lines.append(f"| {os.path.basename(path)} | {key} | {g['cert'].size // 2} | {stat(g['cert'])} | "
                         f"{stat(g['cert'][g['near']])} | {stat(g['fit'])} | {stat(g['fit'][g['near']])} |")
    text = "\n".join(lines) + "\n"
    if out_path:
        tmp = out_path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, out_path)
    print(text, end="")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
