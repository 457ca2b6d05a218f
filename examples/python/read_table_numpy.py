"""Reads a table with tools/read_table.py alone (numpy and h5py, nothing built).

Run from the repository root: /usr/bin/python3 examples/python/read_table_numpy.py
"""
import sys

sys.path.insert(0, "tools")
import numpy as np  # noqa: E402
from read_table import Table  # noqa: E402

t = Table("tables/acrylic.h5")
c = t.curves("acrylic", 0, "fraction_0.25")
rho = np.linspace(-np.pi, np.pi, 9)  # rad
alpha, beta = c.upper(rho), c.lower(rho)  # numpy in, numpy out, rad/m
for r, lo, hi in zip(rho, beta, alpha):
    print(f"rho {r:+.4f} rad: omega in [{lo:.4f}, {hi:.4f}] rad/m")
