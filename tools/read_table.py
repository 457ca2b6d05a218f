#!/usr/bin/env python3
"""Load a pullbounds table (tables/SCHEMA.md) and evaluate its Fourier fits.

Needs Debian's python3-h5py and python3-numpy (run with /usr/bin/python3).
Units: rho in radians, omega in radians per metre of contact travel.

    from read_table import Table
    t = Table("tables/acrylic.h5")
    c = t.curves("acrylic", 0, "fraction_0.25")
    alpha = c.upper(rho)          # numpy arrays in, numpy arrays out
    beta = c.lower(rho)

Command line: read_table.py TABLE                 (summary)
              read_table.py TABLE --eval OBJECT CONTACT CLASS RHO [RHO ...]
"""
import sys

import h5py
import numpy as np

SCHEMA_MAJOR = 1


class TableError(Exception):
    pass


def _text(value):
    """HDF5 fixed-length strings arrive as bytes: decode them."""
    return value.decode("utf-8") if isinstance(value, (bytes, np.bytes_)) else str(value)


class Fourier:
    """f(rho) = a0 + sum_k a_k cos(k rho) + b_k sin(k rho)
                + kink_zero |sin(rho/2)| + kink_pi |cos(rho/2)|."""

    def __init__(self, a, b, kink_zero=0.0, kink_pi=0.0):
        self.a = np.asarray(a, dtype=float)
        self.b = np.asarray(b, dtype=float)
        self.kink_zero = float(kink_zero)
        self.kink_pi = float(kink_pi)

    @property
    def order(self):
        return len(self.a) - 1

    def __call__(self, rho):
        rho = np.asarray(rho, dtype=float)
        k = np.arange(len(self.a))
        kr = np.multiply.outer(rho, k)
        return (np.cos(kr) @ self.a + np.sin(kr) @ self.b
                + self.kink_zero * np.abs(np.sin(0.5 * rho)) + self.kink_pi * np.abs(np.cos(0.5 * rho)))

    def derivative(self, rho):
        rho = np.asarray(rho, dtype=float)
        k = np.arange(len(self.a))
        kr = np.multiply.outer(rho, k)
        # Kinks: d|sin(r/2)|/dr = sgn(sin r) |cos(r/2)| / 2, d|cos(r/2)|/dr = -sgn(sin r) |sin(r/2)| / 2.
        s1 = np.sin(rho)
        sgn = 0.5 * np.sign(s1) * (np.abs(s1) > 1e-15)
        return (np.cos(kr) @ (k * self.b) - np.sin(kr) @ (k * self.a)
                + sgn * (self.kink_zero * np.abs(np.cos(0.5 * rho)) - self.kink_pi * np.abs(np.sin(0.5 * rho))))


def _series(group):
    """A fit group; schema 1.0 groups have no kink attributes (they are 0)."""
    return Fourier(group["a"][:], group["b"][:],
                   group.attrs.get("kink_zero", 0.0), group.attrs.get("kink_pi", 0.0))


class Curves:
    def __init__(self, group, rho):
        self.key = group.name.rsplit("/", 1)[-1]
        self.rho = rho
        self.omega_lo = group["omega_lo"][:]
        self.omega_hi = group["omega_hi"][:]
        self.status = group["status"][:]
        self.feasible = bool(group.attrs["feasible"])
        self.upper = self.lower = None
        if self.feasible:
            self.upper = _series(group["upper"])
            self.lower = _series(group["lower"])


class Table:
    def __init__(self, path):
        self.path = path
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise TableError(f"{path}: not an HDF5 file ({e})") from e
        with f:
            if _text(f.attrs.get("format", b"")) != "pullbounds-table":
                raise TableError(f"{path}: not a pullbounds table")
            major = int(f.attrs["schema_major"])
            if major != SCHEMA_MAJOR:
                raise TableError(f"{path}: schema_major = {major}: this reader supports {SCHEMA_MAJOR}.x")
            self.classes = _text(f.attrs["classes"]).split(",")
            self.config_text = _text(f["config_text"][()])
            self.objects = {}
            for name, og in f["objects"].items():
                contacts = []
                k = 0
                while f"contact_{k:03d}" in og:
                    cg = og[f"contact_{k:03d}"]
                    rho = cg["rho"][:]
                    contacts.append({
                        "contact": cg["contact"][:], "cop": cg["cop"][:], "rho": rho,
                        "classes": {key: Curves(cg[key], rho) for key in self.classes},
                    })
                    k += 1
                self.objects[name] = {
                    "support": og["support"][:],
                    "outline_vertices": og["outline_vertices"][:],
                    "outline_offsets": og["outline_offsets"][:],
                    "contacts": contacts,
                }

    def curves(self, obj, contact, class_key):
        class_key = class_key.replace(":", "_")
        try:
            return self.objects[obj]["contacts"][contact]["classes"][class_key]
        except (KeyError, IndexError) as e:
            raise TableError(f"{self.path}: no curves for {obj}/{contact}/{class_key}") from e


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    t = Table(argv[1])
    if len(argv) > 2 and argv[2] == "--eval":
        obj, contact, key = argv[3], int(argv[4]), argv[5]
        rho = np.array([float(r) for r in argv[6:]])
        c = t.curves(obj, contact, key)
        for r, up, lo in zip(rho, c.upper(rho), c.lower(rho)):
            print(f"{r!r},{up!r},{lo!r}")
        return 0
    for name, o in t.objects.items():
        print(f"{name}: {len(o['support'])} support points, {len(o['contacts'])} contacts")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
