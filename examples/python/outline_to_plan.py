"""From an outline to a planned pull, plotted.

Run from the repository root:
  PYTHONPATH=build/python /usr/bin/python3 examples/python/outline_to_plan.py [pull.png]
(or with the package pip-installed; it writes pull.png and bracket.h5 where it runs)
"""
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pullbounds as pb  # noqa: E402

figure = sys.argv[1] if len(sys.argv) > 1 else "pull.png"
os.chdir(os.path.dirname(os.path.abspath(figure)) or ".")

# 1. An object: an L-shaped bracket, body frame, metres (either orientation).
outline = np.array([[0, 0], [0.08, 0], [0.08, 0.03], [0.03, 0.03], [0.03, 0.07], [0, 0.07]])
bracket = pb.Object(outline, grid_spacing=0.004, cop=("press_pull", 1 / 3))
contact = (0.08, 0.015)  # where the finger holds it, body frame, m

# 2. Its bounds at every pull direction, online (milliseconds).
rho = np.linspace(-np.pi, np.pi, 201)
lo, hi = bracket.bounds(contact, rho, "fraction:0.5")  # rad/m
print("bracket: omega_lo(0.5) %.4f, omega_hi(0.5) %.4f rad/m" % tuple(bracket.bounds(contact, 0.5, "fraction:0.5")))

# 3. A pull of the bracket itself to a goal pose (x, y in m, body rotation in
#    rad), with bounds certified in memory at that contact (seconds), and its
#    guarantee: the final orientation holds for every distribution of the class.
plan = pb.plan(bracket, start=(0.3, 0.3, 0.0), goal=(0.55, 0.4, 1.2), workspace=(0.91, 0.61),
               contacts=[contact], class_key="fraction:0.5")
print(plan.status, "contact", plan.contact, "cost", round(plan.cost, 3))

# 4. The same bounds as a certified table file, for pullbounds-plan,
#    pullbounds-simulate and other planners (pullbounds-verify accepts it).
bracket.save_table("bracket.h5", [contact], ["fraction:0.5"], name="bracket")
s, x, y, lower, upper = plan.predicted.T
print("final theta in [%.4f, %.4f] rad" % (lower[-1], upper[-1]))

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
a.plot(rho, hi, label="omega_hi")
a.plot(rho, lo, label="omega_lo")
a.set_xlabel("rho (rad)")
a.set_ylabel("omega (rad/m)")
a.legend()
a.set_title("bracket, fraction 0.5")
b.plot(x, y, "k-")
b.set_aspect("equal")
b.set_xlabel("x (m)")
b.set_ylabel("y (m)")
b.set_title("contact path of the planned pull")
fig.savefig(figure, dpi=80)
print("wrote", figure)
