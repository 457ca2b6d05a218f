#!/usr/bin/env python3
"""A first day with the Python package, end to end, as a new user would.

usage: python_package_test.py BUILD_DIR SOURCE_DIR WORK_DIR

1. pip installs the package offline into a fresh venv made with
   --system-site-packages (`pip install --no-build-isolation --no-index .`;
   PULLBOUNDS_BUILD_DIR points the CMake step at BUILD_DIR, so nothing is
   compiled twice);
2. from another folder, with that venv's interpreter: the version agrees
   across importlib.metadata, the module and CMakeLists.txt; the shipped
   tables are found and load, through the extension and pullbounds.read_table;
3. a new polygon (an L-shaped bracket) becomes a certified table with
   Object.save_table, which pullbounds-verify accepts (also recomputing
   samples); a pull is planned from it both ways (Table + plan, and plan with
   the Object itself), and by pullbounds-plan without --class (the table's
   own class is the default);
4. pullbounds-simulate --plan replays the plan file with a random
   distribution of the class: every node inside the bounds, the bounds those
   of the plan; tools/plot_plan.py draws it.
"""
import os
import re
import shutil
import subprocess
import sys
import textwrap

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "support"))
from checks import Checks  # noqa: E402

build, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
bin_dir = os.path.join(build, "bin")
checks = Checks()
check = checks.expect


def run(cmd, cwd, env=None, what=None, fatal=False):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    ok = r.returncode == 0
    check(ok, f"{what or cmd[0]}: exit {r.returncode}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    if fatal and not ok:
        sys.exit(f"python_package_test: {what} failed; nothing else can run")
    return r


shutil.rmtree(work, ignore_errors=True)
os.makedirs(os.path.join(work, "elsewhere"))
venv = os.path.join(work, "venv")
run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], work, what="python3 -m venv", fatal=True)
py = os.path.join(venv, "bin", "python")
env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
env["PULLBOUNDS_BUILD_DIR"] = build
env["MPLBACKEND"] = "Agg"
r = run([py, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--quiet", source], work,
        env=env, what="pip install --no-build-isolation --no-index .", fatal=True)

with open(os.path.join(source, "CMakeLists.txt")) as f:
    cmake_version = re.search(r"project\(pullbounds VERSION ([0-9.]+)", f.read()).group(1)

script = textwrap.dedent(f"""
    import importlib.metadata, json, os, sys
    import numpy as np
    import pullbounds as pb
    from pullbounds import read_table
    out = {{}}
    out["file"] = pb.__file__
    out["versions"] = [importlib.metadata.version("pullbounds"), pb.__version__]
    t = pb.Table.open(pb.shipped_table("acrylic"))
    out["acrylic"] = [t.objects(), t.class_keys]
    out["mit_objects"] = read_table.Table(pb.shipped_table("mit")).objects()
    out["read_table_same_api"] = read_table.Table(pb.shipped_table("acrylic")).contacts("acrylic") == t.contacts("acrylic")

    # A new object: an L-shaped bracket (m, body frame).
    outline = [[0, 0], [0.08, 0], [0.08, 0.03], [0.03, 0.03], [0.03, 0.07], [0, 0.07]]
    bracket = pb.Object(outline, grid_spacing=0.01, cop=("press_pull", 1 / 3))
    contacts = [(0.08, 0.015), (0.015, 0.07)]
    summary = bracket.save_table("bracket.h5", contacts, ["exact"], samples=41, name="bracket")
    out["summary"] = summary
    tb = pb.Table.open("bracket.h5")
    start, goal, ws = (0.3, 0.3, 0.0), (0.5, 0.4, 1.0), (0.91, 0.61)
    p1 = pb.plan(tb, "bracket", start, goal, ws)
    p2 = pb.plan(bracket, start, goal, ws, contacts=contacts, class_key="exact", samples=41)
    out["plans"] = [[p.status, p.contact, float(p.predicted[-1, 3]), float(p.predicted[-1, 4])] for p in (p1, p2)]
    print(json.dumps(out))
""")
with open(os.path.join(work, "first_day.py"), "w") as f:
    f.write(script)
r = run([py, os.path.join(work, "first_day.py")], os.path.join(work, "elsewhere"), env=env, what="first_day.py",
        fatal=True)
import json  # noqa: E402

out = json.loads(r.stdout.strip().splitlines()[-1])
check(out["file"].startswith(venv), f"pullbounds imported from {out['file']}, not from the venv")
check(out["versions"] == [cmake_version, cmake_version], f"versions {out['versions']} vs CMake {cmake_version}")
check(out["acrylic"] == [["acrylic"], ["fraction_0.25", "exact"]], f"shipped acrylic table: {out['acrylic']}")
check(len(out["mit_objects"]) == 11, f"shipped MIT table via read_table: {out['mit_objects']}")
check(out["read_table_same_api"], "read_table.Table.contacts differs from pullbounds.Table.contacts")
check(out["summary"]["curves"] == 4 and out["summary"]["infeasible_curves"] == 0, f"save_table: {out['summary']}")
for i, (status, contact, lo, hi) in enumerate(out["plans"]):
    check(status == "planned" and contact in (0, 1) and lo <= hi, f"plan route {i + 1}: {out['plans'][i]}")

elsewhere = os.path.join(work, "elsewhere")
table = os.path.join(elsewhere, "bracket.h5")
r = run([os.path.join(bin_dir, "pullbounds-verify"), table, "--recompute", "20"], elsewhere,
        what="pullbounds-verify --recompute 20 bracket.h5")
check(": ok" in r.stdout, f"verify: {r.stdout} {r.stderr}")
r = run([os.path.join(bin_dir, "pullbounds-plan"), "--table", table, "--start", "0.3,0.3,0", "--goal", "0.5,0.4,1",
         "--workspace", "0.91,0.61", "-o", "plan.csv"], elsewhere, what="pullbounds-plan (default class)")
check('"class_key":"exact"' in r.stdout, f"pullbounds-plan's default class is not the table's: {r.stdout}")
r = run([os.path.join(bin_dir, "pullbounds-simulate"), "--table", table, "--plan", "plan.csv", "--distribution",
         "random:1", "-o", "run.csv"], elsewhere, what="pullbounds-simulate --plan")
m = re.search(r"(\d+) of (\d+) nodes outside", r.stderr)
check(m is not None and m.group(1) == "0", f"replay left the bounds: {r.stderr}")
m = re.search(r"bounds within ([0-9.e+-]+) rad of the plan's", r.stderr)
check(m is not None and float(m.group(1)) <= 1e-9, f"replay's bounds are not the plan's: {r.stderr}")
run(["/usr/bin/python3", os.path.join(source, "tools", "plot_plan.py"), "plan.csv", "--table", table, "--run",
     "run.csv", "-o", "plan.png"], elsewhere, env=env, what="tools/plot_plan.py")
check(os.path.isfile(os.path.join(elsewhere, "plan.png")) and os.path.getsize(os.path.join(elsewhere, "plan.png")) > 10000,
      "plot_plan.py wrote no figure")

if checks.failed:
    print(f"python_package_test: {checks.failed} failure(s)")
    sys.exit(1)
print("python_package_test: pip install, shipped tables, save_table, both plan routes, replay and plot")
shutil.rmtree(work, ignore_errors=True)
