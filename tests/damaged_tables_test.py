#!/usr/bin/env python3
"""Damaged tables are refused by every loader (docs/theory.md §11): pullbounds-verify,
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
sys.path.insert(0, os.path.join(src, "tests", "support"))
from checks import Checks  # noqa: E402

os.makedirs(work, exist_ok=True)
checks = Checks()
check = checks.check


def numbers(path):
    """Every number the Python reader exposes, for 'loaded with the same numbers'."""
    t = read_table.Table(path)
    out = []
    rho = np.linspace(-np.pi, np.pi, 97)
    for o in t.entries.values():
        for c in o["contacts"]:
            for k in c["classes"].values():
                out += [k.omega_lo, k.omega_hi, k.cell_upper.ravel(), k.cell_lower.ravel()]
                if k.feasible:
                    out += [k.upper(rho), k.lower(rho)]
    return np.concatenate(out)


reference = numbers(good)
t = read_table.Table(good)
obj = t.objects()[0]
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
    # The file digest too: these edits are deliberate, and what they test is
    # the content digest and the proofs behind it (the file digest alone is
    # tested by the truncations and bit flips below).
    read_table.sign_file(path)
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

# Sweep and shard files carry the same digest and the commit that wrote them:
# fit and merge refuse an edited one, merge refuses shards of two builds.
smoke = os.path.join(src, "configs", "smoke.yaml")
shards = [os.path.join(work, f"shard{k}.h5") for k in range(2)]
for k, path in enumerate(shards):
    subprocess.run([os.path.join(bin_dir, "pullbounds-sweep"), smoke, "-o", path, "--shard", f"{k}/2"],
                   capture_output=True, check=True)


def stage(*args):
    out = os.path.join(work, "stage_out.h5")
    if os.path.exists(out):
        os.remove(out)
    r = subprocess.run([os.path.join(bin_dir, args[0])] + list(args[1:]) + ["-o", out], capture_output=True, text=True)
    return r, os.path.exists(out)


def edited_shard(name, edit, resign=False):
    path = os.path.join(work, name + ".h5")
    shutil.copyfile(shards[0], path)
    with h5py.File(path, "r+") as f:
        edit(f)
        if resign:
            f.attrs["content_sha256"] = np.bytes_(read_table.content_digest(f).encode())
    read_table.sign_file(path)  # deliberate: the checks behind the file digest are under test
    return path


def bump_sample(f):
    task = sorted(f["tasks"].keys())[0]
    f[f"tasks/{task}/omega_hi"][3] += 1.0


def other_commit(f):
    f.attrs["git_commit"] = np.bytes_(b"0123456789abcdef0123456789abcdef01234567")


r, written = stage("pullbounds-merge", smoke, *shards)
check("merge of two good shards", r.returncode == 0 and written, r.stderr)
edited = edited_shard("shard_edited", bump_sample)
for tool, args in (("pullbounds-fit", [smoke, edited]), ("pullbounds-merge", [smoke, edited, shards[1]])):
    r, written = stage(tool, *args)
    check(f"{tool} refuses an edited shard", r.returncode == 1 and "digest mismatch" in r.stderr and not written
          and r.stderr.count("\n") == 1, r.stderr)
foreign = edited_shard("shard_other_commit", other_commit, resign=True)
r, written = stage("pullbounds-merge", smoke, foreign, shards[1])
check("merge refuses shards of two builds", r.returncode == 1 and "one build" in r.stderr and not written, r.stderr)

# Recomputation catches what a re-signed edit hides from the digest: a table of
# the smoke config, a sample moved inwards by 1e-3 rad/m and re-signed.
merged = os.path.join(work, "smoke.sweep.h5")
smoke_table = os.path.join(work, "smoke.h5")
subprocess.run([os.path.join(bin_dir, "pullbounds-merge"), smoke, *shards, "-o", merged], capture_output=True, check=True)
subprocess.run([os.path.join(bin_dir, "pullbounds-fit"), smoke, merged, "-o", smoke_table], capture_output=True,
               check=True)
verify = os.path.join(bin_dir, "pullbounds-verify")
r = subprocess.run([verify, smoke_table, "--recompute", "all"], capture_output=True, text=True)
check("verify --recompute all accepts a fresh table", r.returncode == 0 and "consistent" in r.stdout, r.stdout + r.stderr)
edited_table = os.path.join(work, "smoke_edited.h5")
shutil.copyfile(smoke_table, edited_table)
with h5py.File(edited_table, "r+") as f:
    g = f["objects/square/contact_000/exact"]
    g["omega_hi"][5] -= 1e-3
    f.attrs["content_sha256"] = np.bytes_(read_table.content_digest(f).encode())
read_table.sign_file(edited_table)  # re-signed like someone editing on purpose
plain = subprocess.run([verify, edited_table], capture_output=True, text=True)
deep = subprocess.run([verify, edited_table, "--recompute", "all"], capture_output=True, text=True)
check("a re-signed sample edit passes the digest (what the digest cannot see)",
      plain.returncode == 0 or "sample" in plain.stderr, plain.stdout + plain.stderr)
check("verify --recompute all refuses the re-signed sample edit",
      deep.returncode == 1 and "recomputation disagrees" in deep.stderr and ": ok" not in deep.stdout, deep.stderr)

sys.exit(checks.finish())
