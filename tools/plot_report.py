#!/usr/bin/env python3
"""Figures of the Table I report (docs/theory.md §8), from the bound tables (h5py).

    plot_report.py --table tables/mit.h5 --object rect1 --contact 3 \
                   --table1 reports/table1.csv --out-dir reports

Writes, under --out-dir:
  phase_OBJECT_cK.png   alpha (upper) and beta (lower) against rho for every
                        class: table samples (dots) and Fourier fits (lines),
                        the paper's Figure 3;
  object_OBJECT_cK.png  the discretised object (support points), its outline,
                        the contact, the CoP and the Peshkin disc;
  table1_bars.png       the Table I distances (mean +- sample std) as bars.
Units: rho in degrees on the axes, omega in rad per metre of contact travel,
distances in metres. Needs Debian's python3-matplotlib, -h5py, -numpy.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_table import Table  # noqa: E402

COLOURS = {"exact": "tab:blue", "peshkin": "tab:red"}


def colour(key):
    return COLOURS.get(key, "tab:green")


def label(key):
    return key.replace("fraction_", "fraction ")


def phase_plot(plt, table, obj, k, path):
    rho_fine = np.linspace(-np.pi, np.pi, 2001)
    fig, ax = plt.subplots(figsize=(8, 5))
    for key in table.classes:
        c = table.curves(obj, k, key)
        if not c.feasible:
            ax.plot([], [], " ", label=f"{label(key)}: empty class (docs/theory.md §3)")
            continue
        col = colour(key)
        deg = np.degrees(c.rho)
        ax.plot(deg, c.omega_hi, ".", ms=3, color=col)
        ax.plot(deg, c.omega_lo, ".", ms=3, color=col)
        ax.plot(np.degrees(rho_fine), c.upper(rho_fine), "-", lw=1.2, color=col,
                label=f"{label(key)}: alpha (upper), K = {c.upper.order}")
        ax.plot(np.degrees(rho_fine), c.lower(rho_fine), "--", lw=1.2, color=col,
                label=f"{label(key)}: beta (lower), K = {c.lower.order}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 45))
    ax.set_xlabel("rho: deviation from the stable pose [deg]")
    ax.set_ylabel("omega [rad per metre of contact travel]")
    ax.set_title(f"{obj}, contact {k}: bound curves (dots: samples, lines: conservative fits)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def object_plot(plt, table, obj, k, path):
    o = table.entries[obj]
    c = o["contacts"][k]
    verts, offs = o["outline_vertices"], o["outline_offsets"]
    fig, ax = plt.subplots(figsize=(6, 6))
    sup = o["support"]
    ax.plot(sup[:, 0], sup[:, 1], ".", ms=2, color="0.6", label=f"{len(sup)} support points")
    for p in range(len(offs) - 1):
        poly = verts[offs[p]:offs[p + 1]]
        closed = np.vstack([poly, poly[:1]])
        ax.plot(closed[:, 0], closed[:, 1], "-", color="k", lw=1.2, label="outline" if p == 0 else None)
    cop = c["cop"]
    radius = np.max(np.hypot(verts[:, 0] - cop[0], verts[:, 1] - cop[1]))
    t = np.linspace(0, 2 * np.pi, 101)
    ax.plot(cop[0] + radius * np.cos(t), cop[1] + radius * np.sin(t), "-", color=colour("peshkin"), lw=1,
            label=f"Peshkin disc (r = {1000 * radius:.1f} mm)")
    for j, other in enumerate(o["contacts"]):
        ax.plot(*other["contact"], "o", ms=4, color="tab:orange" if j == k else "none", mec="tab:orange")
    ax.plot(*c["contact"], "o", ms=7, color="tab:orange", label=f"contact {k} (others hollow)")
    ax.plot(*cop, "x", ms=9, mew=2, color="tab:blue", label="CoP")
    ax.set_aspect("equal")
    ax.set_xlabel("body x [m]")
    ax.set_ylabel("body y [m]")
    ax.set_title(f"{obj}: discretised support, contact {k}, CoP, Peshkin disc")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best", framealpha=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def bar_chart(plt, table1_csv, path):
    with open(table1_csv) as f:
        rows = list(csv.DictReader(f))
    families = list(dict.fromkeys(r["family"] for r in rows))
    classes = list(dict.fromkeys(r["class"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=False)
    width = 0.8 / len(classes)
    for ax, bound in zip(axes, ["upper", "lower"]):
        for i, key in enumerate(classes):
            cells = {r["family"]: r for r in rows if r["class"] == key and r["bound"] == bound}
            mean = [float(cells[f]["mean"]) if f in cells else np.nan for f in families]
            std = [float(cells[f]["std"]) if f in cells else np.nan for f in families]
            x = np.arange(len(families)) + (i - (len(classes) - 1) / 2) * width
            ax.bar(x, mean, width, yerr=std, capsize=3, color=colour(key), label=label(key))
        ax.set_xticks(np.arange(len(families)))
        ax.set_xticklabels(families)
        ax.set_ylabel("distance to converge 90 -> 1 deg [m]")
        ax.set_title(f"{bound} bound (mean +- sample std)")
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Table I: distance pulled until the deviation falls to 1 degree")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", required=True)
    ap.add_argument("--object", required=True)
    ap.add_argument("--contact", type=int, default=0)
    ap.add_argument("--table1", help="reports/table1.csv for the bar chart")
    ap.add_argument("--out-dir", required=True)
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = Table(args.table)
    if args.object not in table.entries:
        sys.exit(f"plot_report: {args.table}: no object '{args.object}' (has: {', '.join(table.entries)})")
    n = len(table.entries[args.object]["contacts"])
    if not 0 <= args.contact < n:
        sys.exit(f"plot_report: --contact {args.contact}: object '{args.object}' has contacts 0..{n - 1}")
    os.makedirs(args.out_dir, exist_ok=True)
    stem = f"{args.object}_c{args.contact}"
    outputs = [os.path.join(args.out_dir, f"phase_{stem}.png"), os.path.join(args.out_dir, f"object_{stem}.png")]
    phase_plot(plt, table, args.object, args.contact, outputs[0])
    object_plot(plt, table, args.object, args.contact, outputs[1])
    if args.table1:
        outputs.append(os.path.join(args.out_dir, "table1_bars.png"))
        bar_chart(plt, args.table1, outputs[-1])
    for p in outputs:
        print(f"plot_report: {p}")


if __name__ == "__main__":
    main()
