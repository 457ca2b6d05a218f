#!/usr/bin/env python3
"""Plot one simulated pulling trial like the paper's Figure 6.

    plot_pulling.py --table tables/acrylic.h5 --dir reports -o reports/pulling_trial.png

Reads DIR/pulling.json (figure_trial: contact, start and goal object poses)
and DIR/pulling_trial.csv (s,x,y,lower,upper,theta_true,u_pred,l_pred: contact
position in m, orientations theta in rad, docs/theory.md §2) written by
pullbounds-experiment, and the object's outline from the table. Draws the
planned contact path, the outline at the two extreme orientations the
guaranteed bounds allow (blue: lower, red: upper) along the way, the
simulated object (black), and start and goal poses.
Needs Debian's python3-matplotlib, -h5py, -numpy (run with /usr/bin/python3).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_table import Table  # noqa: E402


def outline_at(verts, contact_body, cop_angle, contact_world, theta):
    """World outline when the contact is at contact_world and theta = psi + cop_angle."""
    psi = theta - cop_angle
    c, s = np.cos(psi), np.sin(psi)
    rel = verts - contact_body
    world = np.column_stack([c * rel[:, 0] - s * rel[:, 1], s * rel[:, 0] + c * rel[:, 1]]) + contact_world
    return np.vstack([world, world[:1]])


def body_outline(verts, pose):
    c, s = np.cos(pose[2]), np.sin(pose[2])
    w = np.column_stack([c * verts[:, 0] - s * verts[:, 1], s * verts[:, 0] + c * verts[:, 1]]) + pose[:2]
    return np.vstack([w, w[:1]])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", required=True)
    ap.add_argument("--dir", required=True, help="directory with pulling.json and pulling_trial.csv")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--every", type=int, default=10, help="draw outlines every N steps")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(os.path.join(args.dir, "pulling.json")) as f:
        summary = json.load(f)
    meta = summary.get("figure_trial")
    if not meta:
        sys.exit(f"plot_pulling: {args.dir}/pulling.json: no figure_trial (the chosen trial found no plan)")
    data = np.genfromtxt(os.path.join(args.dir, "pulling_trial.csv"), delimiter=",", names=True)
    table = Table(args.table)
    obj = table.entries[summary["object"]]
    verts = obj["outline_vertices"][obj["outline_offsets"][0]:obj["outline_offsets"][1]]
    k = meta["contact"]
    contact = obj["contacts"][k]["contact"]
    cop = obj["contacts"][k]["cop"]
    cop_angle = np.arctan2(cop[1] - contact[1], cop[0] - contact[0])

    fig, ax = plt.subplots(figsize=(9, 6.5))
    w, h = summary["workspace_m"]
    ax.plot([0, w, w, 0, 0], [0, 0, h, h, 0], "-", color="0.5", lw=1, label="workspace")
    ax.plot(data["x"], data["y"], "-", color="tab:orange", lw=2, label=f"planned contact path (contact {k})")
    n = len(data["s"])
    for i in list(range(0, n, args.every)) + [n - 1]:
        p = np.array([data["x"][i], data["y"][i]])
        for th, col in ((data["lower"][i], "tab:blue"), (data["upper"][i], "tab:red")):
            o = outline_at(verts, contact, cop_angle, p, th)
            ax.plot(o[:, 0], o[:, 1], "-", color=col, lw=0.7, alpha=0.8)
        o = outline_at(verts, contact, cop_angle, p, data["theta_true"][i])
        ax.plot(o[:, 0], o[:, 1], "-", color="k", lw=1.0)
    ax.plot([], [], "-", color="tab:blue", lw=0.7, label="outline at lower bound")
    ax.plot([], [], "-", color="tab:red", lw=0.7, label="outline at upper bound")
    ax.plot([], [], "-", color="k", lw=1.0, label="simulated object")
    g = body_outline(verts, np.array(meta["goal"]))
    ax.fill(g[:, 0], g[:, 1], color="tab:green", alpha=0.25, label="goal pose")
    s = body_outline(verts, np.array(meta["start"]))
    ax.fill(s[:, 0], s[:, 1], color="0.6", alpha=0.3, label="start pose")
    width = np.degrees(data["upper"][-1] - data["lower"][-1])
    ax.set_title(f"trial {meta['trial']}: {summary['class']} bounds, final width {width:.2f} deg, "
                 f"{n - 1} steps, {data['s'][-1]:.3f} m pulled")
    ax.set_aspect("equal")
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(args.output, dpi=130)
    print(f"plot_pulling: {args.output}")


if __name__ == "__main__":
    main()
