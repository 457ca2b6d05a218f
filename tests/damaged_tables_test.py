#!/usr/bin/env python3
"""Damaged tables are refused by every loader (SPEC 11): pullbounds-verify,
the C++ runtime (pullbounds-simulate --table) and tools/read_table.py; none is
loaded with different numbers.

usage: damaged_tables_test.py GOOD_TABLE BIN_DIR SOURCE_DIR WORK_DIR
Prints 'N passed, N failed' and exits 0 only when every case passed.
"""
import os
import random
import shutil
import subprocess
import sys

import h5py
import numpy as np

good, bin_dir, src, work = sys.argv[1:5]
sys.path.insert(0, os.path.join(src, "tools"))
import read_table  # noqa: E402

os.makedirs(work, exist_ok=True)
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name}: {detail}")


def numbers(path):
    """Every number the Python reader exposes, for 'loaded with the same numbers'."""
    t = read_table.Table(path)
    out = []
    rho = np.linspace(-np.pi, np.pi, 97)
    for o in t.objects.values():
        for c in o["contacts"]:
            for k in c["classes"].values():
                out += [k.omega_lo, k.omega_hi, k.cell_upper.ravel(), k.cell_lower.ravel()]
                if k.feasible:
                    out += [k.upper(rho), k.lower(rho)]
    return np.concatenate(out)


reference = numbers(good)
t = read_table.Table(good)
obj = next(iter(t.objects))
base = f"objects/{obj}/contact_000/{t.classes[0]}"


def refused_everywhere(name, path, expect_refusal=True):
    v = subprocess.run([os.path.join(bin_dir, "pullbounds-verify"), path], capture_output=True, text=True)
    s = subprocess.run([os.path.join(bin_dir, "pullbounds-simulate"), "--table", path, "--object", obj, "--contact",
                        "0", "--class", t.classes[0].replace("_", ":", 1), "--path",
                        os.path.join(src, "configs", "paths", "s_curve.csv"), "--start", "0,0,2.5", "-o",
                        os.path.join(work, "sim.csv")], capture_output=True, text=True)
    try:
        same = np.array_equal(numbers(path), reference)
        py_refused = False
    except read_table.TableError as e:
        same, py_refused = False, True
        py_msg = str(e)
    if not expect_refusal:
        check(name + " (harmless: loads with the same numbers)",
              (v.returncode == 0 and s.returncode == 0 and same) or (v.returncode == 1 and py_refused),
              f"verify {v.returncode} simulate {s.returncode} same {same}")
        return
    check(name + ": pullbounds-verify refuses", v.returncode == 1 and path in v.stderr and not v.stdout, v.stdout + v.stderr)
    check(name + ": C++ runtime refuses", s.returncode == 1 and path in s.stderr and "\n" not in s.stderr.strip(),
          s.stderr)
    check(name + ": read_table.py refuses", py_refused and path in py_msg, "loaded")


def damaged(name, edit, resign=False):
    path = os.path.join(work, name + ".h5")
    shutil.copyfile(good, path)
    with h5py.File(path, "r+") as f:
        edit(f)
        if resign:  # recompute the digest, as someone editing on purpose would
            f.attrs["content_sha256"] = np.bytes_(read_table.content_digest(f).encode())
    return path


def scale_coefficient(f):
    f[base + "/upper/a"][3] *= 1.001


def lift_lower(f):
    f[base + "/lower/a"][0] += 5.0


def change_sample(f):
    f[base + "/omega_hi"][10] += 1e-6


def swap_fits(f):
    g = f[base]
    g.move("upper", "tmp")
    g.move("lower", "upper")
    g.move("tmp", "lower")


def delete_kink(f):
    del f[base + "/upper"].attrs["kink_zero"]


for name, edit in [("coefficient_x1.001", scale_coefficient), ("lower_fit_lifted", lift_lower),
                   ("sample_changed", change_sample), ("upper_lower_swapped", swap_fits),
                   ("kink_zero_deleted", delete_kink)]:
    refused_everywhere(name, damaged(name, edit))
# Re-signed after the edit: the digest matches, the proofs must still catch the unsafe ones.
refused_everywhere("lower_fit_lifted_resigned", damaged("lower_fit_lifted_resigned", lift_lower, resign=True))
refused_everywhere("upper_lower_swapped_resigned", damaged("upper_lower_swapped_resigned", swap_fits, resign=True))

# Truncation and random bit flips: refused, or (a flip in unused bytes) the same numbers.
size = os.path.getsize(good)
for frac in (0.999, 0.5, 0.01):
    path = os.path.join(work, f"truncated_{frac}.h5")
    with open(good, "rb") as src_f, open(path, "wb") as dst:
        dst.write(src_f.read(int(size * frac)))
    refused_everywhere(f"truncated_{frac}", path)
rng = random.Random(20261214)
for trial in range(12):
    path = os.path.join(work, f"bitflip_{trial}.h5")
    data = bytearray(open(good, "rb").read())
    for _ in range(1 + trial % 3):
        i = rng.randrange(len(data))
        data[i] ^= 1 << rng.randrange(8)
    open(path, "wb").write(data)
    refused_everywhere(f"bitflip_{trial}", path, expect_refusal=False)

print(f"{passed} passed, {failed} failed")
sys.exit(0 if failed == 0 else 1)
