#!/usr/bin/env python3
"""Draws a few cluttered scenes of pullbounds-clutter-experiment: obstacles,
the contact path, the object at start and goal, and the swept footprint's
covers (padded hulls, every third segment) that prove the plan clear.

usage: plot_clutter.py DIR/clutter_figure.json -o clutter.png
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("figure_json")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    try:
        with open(a.figure_json) as f:
            fig_data = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_clutter.py: {a.figure_json}: {e}")
    scenes = fig_data.get("scenes", [])
    if not scenes:
        sys.exit(f"plot_clutter.py: {a.figure_json}: no solved scene to draw")
    cols = min(2, len(scenes))
    rows = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 4.6 * rows), squeeze=False)
    for ax, s in zip(axes.flat, scenes):
        for c in s["covers"]:
            hull = c["hull"]
            if len(hull) >= 3:
                ax.add_patch(Polygon(hull, closed=True, fc="tab:orange", ec="none", alpha=0.12))
            else:
                xs = [p[0] for p in hull]
                ys = [p[1] for p in hull]
                ax.plot(xs, ys, color="tab:orange", alpha=0.3, lw=4)
        for o in s["obstacles"]:
            ax.add_patch(Polygon(o, closed=True, fc="0.35", ec="k"))
        ax.add_patch(Polygon(s["start"], closed=True, fill=False, ec="tab:green", lw=1.5, label="start"))
        ax.add_patch(Polygon(s["goal"], closed=True, fill=False, ec="tab:red", lw=1.5, label="goal"))
        ax.plot([p[0] for p in s["path"]], [p[1] for p in s["path"]], color="tab:blue", lw=1, label="finger path")
        ax.set_xlim(0, 0.91)
        ax.set_ylim(0, 0.61)
        ax.set_aspect("equal")
        ax.set_title(f"scene {s['scene']}: {s['object']} ({s['method']})")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    for ax in list(axes.flat)[len(scenes):]:
        ax.axis("off")
    axes.flat[0].legend(loc="upper right", fontsize=8)
    fig.suptitle("Plans proven clear for every admissible motion (orange: the covers of the swept footprint)")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
