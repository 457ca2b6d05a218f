#!/usr/bin/env python3
"""Plots one plan written by pullbounds-plan -o PLAN.csv (and, optionally,
its replay by pullbounds-simulate --plan): the contact's path with the
object at the start and at the guaranteed final orientations, and the
guaranteed theta bounds along the pull.

usage: plot_plan.py PLAN.csv [--table T.h5] [--run RUN.csv] -o OUT.png

--table draws the object (its outline from the table the plan was made
with); --run adds the simulated true theta (pullbounds-simulate's CSV).
Units: m, rad (plotted in degrees).
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def read_plan(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "lower" not in rows[0] or "object" not in rows[0]:
        sys.exit(f"plot_plan.py: {path}: not a plan written by pullbounds-plan -o")
    num = {k: np.array([float(r[k]) for r in rows]) for k in ("d", "x", "y", "lower", "upper")}
    num["s"] = np.cumsum(num["d"])
    return rows[0]["object"], int(rows[0]["contact"]), rows[0]["class"], num


def outline_at(table, obj, contact, theta, x, y):
    """The object's outline polygons in the world when the contact is at (x, y) and theta (rad)."""
    e = table.entries[obj]
    c = e["contacts"][contact]
    beta = math.atan2(c["cop"][1] - c["contact"][1], c["cop"][0] - c["contact"][0])
    psi = theta - beta
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    verts, offsets = e["outline_vertices"], e["outline_offsets"]
    out = []
    for a, b in zip(offsets[:-1], offsets[1:]):
        p = (verts[a:b] - c["contact"]) @ rot.T + np.array([x, y])
        out.append(np.vstack([p, p[:1]]))
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("plan")
    ap.add_argument("--table")
    ap.add_argument("--run")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    obj, contact, cls, p = read_plan(a.plan)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    left.plot(p["x"], p["y"], "k-", lw=1.5, label="contact path")
    left.plot(p["x"][0], p["y"][0], "go", label="start")
    left.plot(p["x"][-1], p["y"][-1], "rs", label="end")
    if a.table:
        from read_table import Table
        t = Table(a.table)
        for poly in outline_at(t, obj, contact, p["lower"][0], p["x"][0], p["y"][0]):
            left.plot(poly[:, 0], poly[:, 1], color="tab:green", lw=1)
        for theta, colour in ((p["lower"][-1], "tab:blue"), (p["upper"][-1], "tab:red")):
            for poly in outline_at(t, obj, contact, theta, p["x"][-1], p["y"][-1]):
                left.plot(poly[:, 0], poly[:, 1], color=colour, lw=1)
    left.set_aspect("equal")
    left.set_xlabel("x (m)")
    left.set_ylabel("y (m)")
    left.set_title(f"{obj}, contact {contact}, {cls}")
    left.legend(loc="best", fontsize=8)
    right.fill_between(p["s"], np.degrees(p["lower"]), np.degrees(p["upper"]), color="tab:orange", alpha=0.4,
                       label="guaranteed theta")
    if a.run:
        with open(a.run, newline="") as f:
            run = list(csv.DictReader(f))
        right.plot([float(r["s"]) for r in run], [math.degrees(float(r["theta_true"])) for r in run], "k-", lw=1,
                   label="simulated theta")
    right.set_xlabel("s, contact travel (m)")
    right.set_ylabel("theta (deg)")
    right.set_title(f"final width {math.degrees(p['upper'][-1] - p['lower'][-1]):.2f} deg")
    right.legend(loc="best", fontsize=8)
    fig.tight_layout()
    tmp = a.output + ".tmp.png"
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, a.output)
    print(f"plot_plan.py: wrote {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
