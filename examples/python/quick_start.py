"""The README's Python quick start: a table's bounds, and an object's online.

Run from the repository root: PYTHONPATH=build/python /usr/bin/python3 examples/python/quick_start.py
"""
import pullbounds as pb

t = pb.Table.open("tables/acrylic.h5")
c = t.curves("acrylic", 0, "fraction_0.25")
print("table:", c.lower(0.5), c.upper(0.5))  # rad/m at rho = 0.5 rad
o = pb.Object([[0, 0], [0.08, 0], [0.08, 0.05], [0, 0.05]], grid_spacing=0.004)
print("online:", *o.bounds((0.08, 0.025), 0.5, "exact"))  # rad/m
