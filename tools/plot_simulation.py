#!/usr/bin/env python3
"""Plot one pullbounds-simulate run: the true orientation and its guaranteed
bounds against the distance pulled.

    plot_simulation.py RUN.csv -o RUN.png [--title TEXT]

RUN.csv has the columns s,x,y,theta_true,lower,upper (m, m, m, rad, rad, rad).
Needs Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import sys

import numpy as np


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    want = ["s", "x", "y", "theta_true", "lower", "upper"]
    if header[:6] != want:
        sys.exit(f"{path}: header is {','.join(header)}, expected {','.join(want)}")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(want)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = load(args.csv)
    deg = 180.0 / np.pi
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [3, 2]})
    ax.fill_between(d["s"], d["lower"] * deg, d["upper"] * deg, color="tab:blue", alpha=0.2,
                    label="guaranteed bounds [l, u]")
    ax.plot(d["s"], d["upper"] * deg, color="tab:blue", lw=1)
    ax.plot(d["s"], d["lower"] * deg, color="tab:blue", lw=1)
    ax.plot(d["s"], d["theta_true"] * deg, color="k", lw=1.5, label="simulated theta")
    ax.set_xlabel("distance pulled s [m]")
    ax.set_ylabel("theta: world angle contact -> CoP [deg]")
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    inside = np.all((d["theta_true"] >= d["lower"] - 1e-6) & (d["theta_true"] <= d["upper"] + 1e-6))
    ax.set_title(args.title or f"{args.csv}: truth {'inside' if inside else 'OUTSIDE'} the bounds")
    ax2.plot(d["x"], d["y"], "-", color="tab:gray", lw=1)
    step = max(1, len(d["s"]) // 12)
    for i in range(0, len(d["s"]), step):
        for th, col in ((d["lower"][i], "tab:blue"), (d["upper"][i], "tab:blue"), (d["theta_true"][i], "k")):
            ax2.plot([d["x"][i], d["x"][i] + 0.03 * np.cos(th)], [d["y"][i], d["y"][i] + 0.03 * np.sin(th)],
                     color=col, lw=1 if col != "k" else 1.5)
    ax2.set_aspect("equal")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.set_title("path; contact->CoP: truth (black), bounds (blue)", fontsize=10)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"plot_simulation: {args.output}")


if __name__ == "__main__":
    main()
