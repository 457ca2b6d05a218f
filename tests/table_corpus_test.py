#!/usr/bin/env python3
"""Conformance corpus (docs/theory.md §11): tampered copies of a shipped table,
each re-signed (the content digest recomputed, as someone editing on purpose
would), must be refused by every loader with the same verdict: the C++
runtime (pullbounds-simulate --table), pullbounds-verify, pullbounds-diff,
the Python module and tools/read_table.py. The list of invariants lives in
tables/SCHEMA.md ("What every loader checks").

usage: table_corpus_test.py GOOD_TABLE BIN_DIR SOURCE_DIR BUILD_PYTHON_DIR WORK_DIR
Prints 'N passed, N failed' and exits 0 only when every case passed.
"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

good, bin_dir, src, pydir, work = sys.argv[1:6]
sys.path.insert(0, pydir)
sys.path.insert(0, os.path.join(src, "tools"))  # first: read_table is the source's, whatever the build holds
import read_table  # noqa: E402
sys.path.insert(0, os.path.join(src, "tests", "support"))
from checks import Checks  # noqa: E402
import pullbounds as pb  # noqa: E402

os.makedirs(work, exist_ok=True)
checks = Checks()
check = checks.check


def resign(f):
    """The digest over the file as it now is (read_table's walk at the widths stored)."""
    f.attrs["content_sha256"] = np.bytes_(read_table.content_digest(f, as_stored=True).encode())


t0 = read_table.Table(good)
obj = t0.objects()[0]
keys = t0.classes
cls = keys[0]
O = f"objects/{obj}"
C0 = f"{O}/contact_000"
K0 = f"{C0}/{cls}"


def replace(f, name, data):
    attrs = dict(f[name].attrs)
    del f[name]
    f[name] = data
    for k, v in attrs.items():
        f[name].attrs[k] = v


def swap_contacts(f):
    f[O].move("contact_000", "tmp")
    f[O].move("contact_001", "contact_000")
    f[O].move("tmp", "contact_001")


def soft_link(f):
    del f[f"{O}/contact_001"]
    f[f"{O}/contact_001"] = h5py.SoftLink(f"/{C0}")


def hard_link_twice(f):
    del f[f"{O}/contact_001"]
    f[f"{O}/contact_001"] = f[C0]


def external_link(f):
    # To a private copy: resigning walks the tree, which opens the link's
    # target with this file's write intent (an exclusive HDF5 lock), and the
    # shipped table is read by tests running beside this one.
    target = os.path.join(work, "external_link_target.h5")
    shutil.copyfile(good, target)
    del f[f"{O}/contact_001"]
    f[f"{O}/contact_001"] = h5py.ExternalLink(os.path.abspath(target), f"/{O}/contact_001")


def move_cop(f):
    f[f"{C0}/cop"][0] += 1e-3


def move_contact(f):
    f[f"{C0}/contact"][1] += 1e-3  # the object's record stays: the group disagrees with it


def drop_cells(f):
    for name, rows in (("rho_cells", slice(40, None)), ("cell_upper", slice(40, None)),
                       ("cell_lower", slice(40, None)), ("cell_status", slice(40, None)), ("cell_kind", slice(40, None))):
        if f"{K0}/{name}" in f:
            replace(f, f"{K0}/{name}", f[f"{K0}/{name}"][()][rows])


def reverse_rho(f):
    for k in range(len(f[O].keys())):
        c = f"{O}/contact_{k:03d}"
        if c not in f:
            break
        replace(f, f"{c}/rho", f[f"{c}/rho"][()][::-1])
        for key in keys:
            for name in ("omega_lo", "omega_hi", "status"):
                replace(f, f"{c}/{key}/{name}", f[f"{c}/{key}/{name}"][()][::-1])


def samples_minus_1000(f):
    f[f"{K0}/omega_hi"][...] = -1000.0


def status_2(f):
    f[f"{K0}/status"][...] = 2


def cell_kind_3(f):
    f[f"{K0}/cell_kind"][0] = 3


def status_7(f):
    f[f"{K0}/status"][...] = 7


def feasible_7(f):
    f[K0].attrs["feasible"] = np.int64(7)


def duplicate_class_keys(f):
    f.attrs["classes"] = np.bytes_((keys[0] + "," + ",".join(keys)).encode())


def empty_support(f):
    replace(f, f"{O}/support", np.zeros((0, 2)))


def stale_config_text(f):
    text = read_table._text(f["config_text"][()]) + "\n# edited\n"
    del f["config_text"]
    f["config_text"] = np.bytes_(text.encode())


def bad_fit_order(f):
    f[f"{K0}/upper"].attrs["order"] = np.int64(5)


def bad_offsets(f):
    o = f[f"{O}/outline_offsets"][:]
    o[-1] += 7
    replace(f, f"{O}/outline_offsets", o)


def extra_contact_row(f):
    replace(f, f"{O}/contacts", np.vstack([f[f"{O}/contacts"][:], [[0.0, 0.0]]]))
    replace(f, f"{O}/cops", np.vstack([f[f"{O}/cops"][:], [[0.0, 0.0]]]))


def numbering_gap(f):
    f[O].move("contact_003", "contact_099")


def int64_status(f):
    s = f[f"{K0}/status"][:].astype(np.int64)
    s[0] += 2 ** 32
    replace(f, f"{K0}/status", s)


def float32_samples(f):
    replace(f, f"{K0}/omega_lo", f[f"{K0}/omega_lo"][:].astype(np.float32))


def extra_dataset(f):
    f[f"{K0}/omega_hi_trusted"] = f[f"{K0}/omega_hi"][:] + 1.0


def units_changed(f):
    f.attrs["units"] = np.bytes_(b"length mm; angle deg")


def sample_outside_cell(f):
    f[f"{K0}/omega_hi"][7] += 50.0


cases = [
    ("contact groups swapped", swap_contacts), ("contact group a soft link", soft_link),
    ("contact group a second hard link", hard_link_twice), ("contact group an external link", external_link),
    ("a CoP moved", move_cop), ("a contact moved", move_contact), ("first 40 cells dropped", drop_cells),
    ("rho reversed", reverse_rho), ("omega_hi set to -1000", samples_minus_1000),
    ("status 2 with feasible = 1", status_2), ("feasible = 7", feasible_7),
    ("duplicate class keys", duplicate_class_keys), ("empty support", empty_support),
    ("config_text edited, config_sha256 stale", stale_config_text), ("bad fit order", bad_fit_order),
    ("outline offsets out of range", bad_offsets), ("extra contact rows", extra_contact_row),
    ("gap in contact numbering", numbering_gap), ("int64 status holding 2^32", int64_status),
    ("float32 samples", float32_samples), ("an extra dataset", extra_dataset), ("units changed", units_changed),
    ("a sample outside its cell", sample_outside_cell), ("cell kind 3", cell_kind_3),
    ("sample status 7", status_7),
]

simulate = [os.path.join(bin_dir, "pullbounds-simulate"), "--object", obj, "--contact", "0", "--class",
            cls.replace("_", ":", 1), "--path", os.path.join(src, "configs", "paths", "s_curve.csv"),
            "--start", "0,0,2.5"]
for name, edit in cases:
    path = os.path.join(work, "".join(ch if ch.isalnum() else "_" for ch in name) + ".h5")
    shutil.copyfile(good, path)
    with h5py.File(path, "r+") as f:
        edit(f)
        resign(f)
    read_table.sign_file(path)  # a deliberate edit: the file digest re-signed too
    verdicts = {}
    v = subprocess.run([os.path.join(bin_dir, "pullbounds-verify"), path], capture_output=True, text=True)
    verdicts["verify"] = v.returncode == 1 and path in v.stderr and ": ok" not in v.stdout
    s = subprocess.run(simulate + ["--table", path, "-o", os.path.join(work, "sim.csv")], capture_output=True, text=True)
    verdicts["runtime"] = s.returncode == 1 and path in s.stderr
    d = subprocess.run([os.path.join(bin_dir, "pullbounds-diff"), good, path], capture_output=True, text=True)
    verdicts["diff"] = d.returncode == 1
    try:
        pb.Table.open(path)
        verdicts["python"] = False
    except (ValueError, RuntimeError) as e:
        verdicts["python"] = path in str(e)
    try:
        read_table.Table(path)
        verdicts["read_table"] = False
    except read_table.TableError as e:
        verdicts["read_table"] = path in str(e)
    for loader, refused in verdicts.items():
        check(f"{name}: {loader} refuses", refused,
              {"verify": v.stdout + v.stderr, "runtime": s.stderr, "diff": d.stdout + d.stderr}.get(loader, ""))

# The untouched table passes every loader.
v = subprocess.run([os.path.join(bin_dir, "pullbounds-verify"), good], capture_output=True, text=True)
check("the shipped table verifies", v.returncode == 0, v.stderr)
pb.Table.open(good)
read_table.Table(good)

sys.exit(checks.finish())
