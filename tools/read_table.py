#!/usr/bin/env python3
"""Load a pullbounds table (tables/SCHEMA.md) and evaluate its Fourier fits.

Every table is verified as it loads, as the C++ runtime does: required
attributes present (no defaults), finite numbers, and each fit proven on the
safe side of its certified cells on whole intervals; a table that fails
raises TableError naming the file and what failed.

Needs Debian's python3-h5py and python3-numpy (run with /usr/bin/python3).
Units: rho in radians, omega in radians per metre of contact travel.

    from read_table import Table          # or: from pullbounds.read_table import Table
    t = Table("tables/acrylic.h5")
    t.objects(), t.contacts("acrylic"), t.class_keys   # as pullbounds.Table
    c = t.curves("acrylic", 0, "fraction_0.25")
    alpha = c.upper(rho)          # numpy arrays in, numpy arrays out
    beta = c.lower(rho)

The package `pullbounds` carries this file as `pullbounds.read_table`; here
it runs with nothing built. t.entries holds the parsed objects (dicts).

Command line: read_table.py TABLE                 (summary)
              read_table.py TABLE --eval OBJECT CONTACT CLASS RHO [RHO ...]
"""
import hashlib
import os
import sys

import h5py
import numpy as np

SCHEMA_MAJOR = 2
# The schema's units and conventions strings (lib/runtime/include/pullbounds/
# table_schema.h, kUnits and kConventions): a table must carry exactly these.
UNITS = "length m; angle rad; omega rad per metre of contact travel, counter-clockwise positive"
CONVENTIONS = ("body frame: object coordinates. contact frame at rho: contact at origin, pull along +y, "
               "CoP at d (sin rho, -cos rho); rho = 0 stable, rho = pi unstable. world: theta = angle of "
               "contact->CoP, phi = pull heading, rho = wrap(theta - phi + pi), theta' = omega(rho). "
               "alpha = omega_hi (upper), beta = omega_lo (lower).")
# Samples against their own cells and fits (the C++ reader's kSampleSlack and
# kRhoSlack): samples are root brackets' outer sides, cells and fits bound the truth.
SAMPLE_SLACK = 1e-8
RHO_SLACK = 1e-12
# Round-off allowed below a cell when proving domination, relative to 1 + max |sample|
# (the same as the C++ reader's kDominationSlack).
DOMINATION_SLACK = 1e-11
KINK_SINE = 1e-15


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


def content_digest(f, as_stored=False):
    """SHA-256 of the canonical serialisation of every attribute and dataset
    (the walk of lib/runtime/internal/pullbounds_internal/table_digest.h, byte for byte).
    as_stored: hash whatever widths and kinds the file holds instead of refusing
    those the schema does not use (for tests that re-sign a tampered file, so
    that a width edit is re-signed too)."""
    h = hashlib.sha256()

    def walk(node, path, root):
        for name in sorted(node.attrs.keys()):
            if root and name == "content_sha256":
                continue
            v = node.attrs[name]
            head = f"A {path}@{name}"
            if isinstance(v, (bytes, np.bytes_, str)):
                b = _text(v).encode("utf-8")
                h.update(f"{head} s {len(b)}\n".encode())
                h.update(b)
            elif np.issubdtype(np.asarray(v).dtype, np.integer):
                h.update(f"{head} i8\n".encode())
                h.update(np.asarray(v, dtype="<i8").tobytes())
            elif np.issubdtype(np.asarray(v).dtype, np.floating):
                h.update(f"{head} f8\n".encode())
                h.update(np.asarray(v, dtype="<f8").tobytes())
            elif as_stored:
                h.update(f"{head} f8\n".encode())
                h.update(np.asarray(v, dtype="<f8").tobytes())
            else:
                raise TableError(f"{f.filename}:{path}@{name}: attribute of a type the schema does not use")
        for name in sorted(node.keys()):
            obj = node[name]
            p = f"{path}/{name}"
            if isinstance(obj, h5py.Group):
                walk(obj, p, False)
                continue
            kind = obj.dtype.kind
            # Stored at the schema's widths, as the C++ reader requires: a wider
            # integer would hash (and read) differently in the two readers.
            if kind == "f" and obj.dtype.itemsize != 8 and not as_stored:
                raise TableError(f"{f.filename}:{p}: stored as {8 * obj.dtype.itemsize}-bit floats: the schema stores 64-bit floats")
            if kind in "iu" and (kind != "i" or obj.dtype.itemsize != 4) and not as_stored:
                raise TableError(f"{f.filename}:{p}: stored as {8 * obj.dtype.itemsize}-bit integers: the schema stores 32-bit integers")
            if kind == "f":
                data = np.asarray(obj[()], dtype="<f8")
                h.update(f"D {p} f8 {','.join(str(d) for d in obj.shape)}\n".encode())
                h.update(data.tobytes())
            elif kind in "iu":
                data = np.asarray(obj[()], dtype="<i4")
                h.update(f"D {p} i4 {','.join(str(d) for d in obj.shape)}\n".encode())
                h.update(data.tobytes())
            elif kind in "SOU" or as_stored:
                b = _text(obj[()]).encode("utf-8")
                h.update(f"D {p} s {len(b)}\n".encode())
                h.update(b)
            else:
                raise TableError(f"{f.filename}:{p}: an object of a kind the schema does not use")

    walk(f, "", True)
    return h.hexdigest()


def _attr(group, name):
    """A required attribute: missing is an error, never a default."""
    if name not in group.attrs:
        raise TableError(f"{group.file.filename}:{group.name}/@{name}: required attribute is missing")
    return group.attrs[name]


def _finite(group, name):
    if name not in group:
        raise TableError(f"{group.file.filename}:{group.name}/{name}: missing dataset")
    v = group[name][:]
    if not np.all(np.isfinite(v)):
        raise TableError(f"{group.file.filename}:{group.name}/{name}: not finite")
    return v


def _series(group):
    _only_children(group, {"a", "b"})
    a, b = _finite(group, "a"), _finite(group, "b")
    where = f"{group.file.filename}:{group.name}"
    if a.ndim != 1 or b.shape != a.shape or len(a) == 0:
        raise TableError(f"{where}: coefficient vectors a and b must be non-empty and of one length")
    if int(_attr(group, "order")) != len(a) - 1:
        raise TableError(f"{where}/@order: does not match the coefficient count")
    return Fourier(a, b, float(_attr(group, "kink_zero")), float(_attr(group, "kink_pi")))


def _check_plain_links(f):
    """No soft, external or duplicate links (the C++ h5::check_plain_links)."""
    seen = set()

    def walk(group):
        for name in group.keys():
            link = group.get(name, getlink=True)
            if not isinstance(link, h5py.HardLink):
                kind = "soft" if isinstance(link, h5py.SoftLink) else "external" if isinstance(
                    link, h5py.ExternalLink) else "user-defined"
                raise TableError(f"{f.filename}:{group.name.rstrip('/')}/{name}: a {kind} link "
                                 "(a table holds plain hard links only)")
            obj = group[name]
            addr = h5py.h5o.get_info(obj.id).addr
            if addr in seen:
                raise TableError(f"{f.filename}:{group.name.rstrip('/')}/{name}: a second name for an object "
                                 "reached before (duplicate hard link)")
            seen.add(addr)
            if isinstance(obj, h5py.Group):
                walk(obj)

    walk(f)


def _only_children(group, allowed):
    for name in group.keys():
        if name not in allowed:
            raise TableError(f"{group.file.filename}:{group.name}/{name}: unexpected entry (not in the schema)")


def _value_slope(f, rho, right):
    """f and its one-sided slope (from the right when `right`), as the C++ check_domination."""
    v = f(rho)
    d = f.derivative(rho)
    kink = np.abs(np.sin(rho)) <= KINK_SINE
    if np.any(kink):
        sh, ch = np.sin(0.5 * rho), np.cos(0.5 * rho)
        direction = 1.0 if right else -1.0
        zero = kink & (np.abs(sh) < np.abs(ch))
        pi = kink & ~zero
        d = d + np.where(zero, f.kink_zero * direction * np.sign(ch) * 0.5 * ch, 0.0)
        d = d + np.where(pi, f.kink_pi * (-direction * np.sign(sh)) * (-0.5 * sh), 0.0)
    return v, d


def dominates(f, upper, rho_cells, cert, status, slack, max_depth=24):
    """Proves f >= cert (upper) or f <= cert (lower) on every certified cell, on the
    whole interval: the interpolation and Taylor lower bounds of
    pullbounds/cell_domination.h with M2 = sum k^2 (|a_k| + |b_k|) + (|z| + |p|)/4 + |k1|,
    bisecting until proven. Returns (True, None) or (False, (rho_lo, rho_hi))."""
    k = np.arange(len(f.a))
    m2f = float(np.sum(k * k * (np.abs(f.a) + np.abs(f.b))) + 0.25 * (abs(f.kink_zero) + abs(f.kink_pi)))
    ok = status == 0
    s, t = rho_cells[:-1][ok], rho_cells[1:][ok]
    k0, k1 = cert[ok, 0], cert[ok, 1]
    sign = 1.0 if upper else -1.0

    def h(r, right, k0, k1):
        v, d = _value_slope(f, r, right)
        return sign * (v - k0 - k1 * np.sin(r)), sign * (d - k1 * np.cos(r))

    hs, ds = h(s, True, k0, k1)
    ht, dt = h(t, False, k0, k1)
    for depth in range(max_depth + 1):
        w = t - s
        m2 = m2f + np.abs(k1)
        bound = np.maximum.reduce([np.minimum(hs, ht) - m2 * w * w / 8.0,
                                   np.minimum(hs, hs + ds * w - 0.5 * m2 * w * w),
                                   np.minimum(ht, ht - dt * w - 0.5 * m2 * w * w)])
        bad = bound < -slack
        if not np.any(bad):
            return True, None
        i = int(np.argmax(bad))
        if depth == max_depth or np.any(np.minimum(hs, ht)[bad] < -slack):
            j = int(np.flatnonzero(bad & (np.minimum(hs, ht) < -slack))[0]) if np.any(
                bad & (np.minimum(hs, ht) < -slack)) else i
            return False, (float(s[j]), float(t[j]))
        s, t, hs, ds, ht, dt, k0, k1 = (x[bad] for x in (s, t, hs, ds, ht, dt, k0, k1))
        mid = 0.5 * (s + t)
        hm, dm = h(mid, True, k0, k1)
        s, t = np.concatenate([s, mid]), np.concatenate([mid, t])
        hs, ds = np.concatenate([hs, hm]), np.concatenate([ds, dm])
        ht, dt = np.concatenate([hm, ht]), np.concatenate([dm, dt])
        k0, k1 = np.concatenate([k0, k0]), np.concatenate([k1, k1])
    return False, (float(s[0]), float(t[0]))


def _cells(group, where, prefix_rho, upper, lower, status, kind):
    rho_cells = _finite(group, prefix_rho)
    cu, cl = _finite(group, upper), _finite(group, lower)
    st = group[status][:]
    kd = group[kind][:] if kind in group else None
    if len(rho_cells) < 2 or np.any(np.diff(rho_cells) <= 0):
        raise TableError(f"{where}/{prefix_rho}: must increase strictly")
    n = len(rho_cells) - 1
    if cu.shape != (n, 2) or cl.shape != (n, 2) or st.shape != (n,) or kd is None or kd.shape != (n,):
        raise TableError(f"{where}: cell datasets do not match {prefix_rho}")
    # The enums' values (pullbounds/cell_set.h), as the C++ codec checks them.
    for name, values, allowed in ((status, st, (0, 1, 2)), (kind, kd, (0, 1, 2))):
        bad = np.flatnonzero(~np.isin(values, allowed))
        if bad.size:
            j = int(bad[0])
            raise TableError(f"{where}/{name}: element {j} = {int(values[j])}: must be one of {allowed}")
    return rho_cells, cu, cl, st


def _envelope(cell_rho, cert, upper, rho):
    """The continuous envelope of a certified cell set at rho (lib/runtime/include/
    pullbounds/cell_envelope.h): each cell's k0 + k1 sin(rho) plus linear ramps up
    (upper; down for lower) to the stricter of the two cells' values at every node."""
    sgn = 1.0 if upper else -1.0
    n = len(cell_rho) - 1
    ua = cert[:, 0] + cert[:, 1] * np.sin(cell_rho[:-1])
    ub = cert[:, 0] + cert[:, 1] * np.sin(cell_rho[1:])
    v = np.empty(n + 1)
    v[1:-1] = sgn * np.maximum(sgn * ub[:-1], sgn * ua[1:])
    v[0] = v[-1] = sgn * max(sgn * ua[0], sgn * ub[-1])
    a = sgn * np.maximum(0.0, sgn * (v[:-1] - ua))
    b = sgn * np.maximum(0.0, sgn * (v[1:] - ub))
    x = np.asarray(rho, dtype=float)
    r = x - 2.0 * np.pi * np.floor((x - cell_rho[0]) / (2.0 * np.pi))
    i = np.clip(np.searchsorted(cell_rho, r, side="right") - 1, 0, n - 1)
    t = (r - cell_rho[i]) / (cell_rho[i + 1] - cell_rho[i])
    e = cert[i, 0] + cert[i, 1] * np.sin(r) + a[i] * (1.0 - t) + b[i] * t
    pad = 1e-12 * (1.0 + np.max(np.abs(cert[:, 0]) + np.abs(cert[:, 1]) + np.abs(a) + np.abs(b)))
    return e + sgn * pad


class Curves:
    def certified_upper(self, rho):
        """min(upper fit, cell envelope) at rho (rad -> rad/m): an upper bound proven
        at every rho, never above the fit (docs/runtime.md, cell_envelope.h)."""
        return self._certified(rho, True)

    def certified_lower(self, rho):
        """max(lower fit, cell envelope): the certified lower bound."""
        return self._certified(rho, False)

    def _certified(self, rho, upper):
        if not self.feasible:
            raise TableError(f"{self.key}: the class is empty at this contact")
        fit = (self.upper if upper else self.lower)(rho)
        if np.any(self.cell_status != 0):
            return fit
        e = _envelope(self.cell_rho, self.cell_upper if upper else self.cell_lower, upper, rho)
        if self.dominates == "outer":
            if np.any(self.outer_status != 0):
                return fit
            o = _envelope(self.outer_rho, self.outer_upper if upper else self.outer_lower, upper, rho)
            e = np.maximum(e, o) if upper else np.minimum(e, o)
        return np.minimum(fit, e) if upper else np.maximum(fit, e)

    def __init__(self, group, rho, schema_minor):
        self.key = group.name.rsplit("/", 1)[-1]
        self.rho = rho
        self.omega_lo = group["omega_lo"][:]
        self.omega_hi = group["omega_hi"][:]
        self.status = group["status"][:]
        where = f"{group.file.filename}:{group.name}"
        feasible = int(_attr(group, "feasible"))
        if feasible not in (0, 1):
            raise TableError(f"{where}/@feasible: is {feasible}: must be 0 or 1")
        self.feasible = feasible == 1
        if self.omega_lo.shape != rho.shape or self.omega_hi.shape != rho.shape or self.status.shape != rho.shape:
            raise TableError(f"{where}: samples do not match rho in length")
        if not (np.all(np.isfinite(self.omega_lo)) and np.all(np.isfinite(self.omega_hi))):
            raise TableError(f"{where}: samples not finite")
        allowed = {"omega_lo", "omega_hi", "status", "rho_cells", "cell_upper", "cell_lower", "cell_status", "cell_kind"}
        if self.feasible:
            allowed |= {"upper", "lower"}
        if schema_minor >= 2 and _text(group.attrs.get("dominates", b"")) == "outer":
            allowed |= {"outer_rho_cells", "outer_upper", "outer_lower", "outer_status", "outer_kind"}
        _only_children(group, allowed)
        expected = 0 if self.feasible else 1
        if np.any(self.status != expected):
            j = int(np.flatnonzero(self.status != expected)[0])
            raise TableError(f"{where}/status: status[{j}] = {int(self.status[j])}: " +
                             ("a feasible class has every sample solved (status 0)" if self.feasible
                              else "an empty class (feasible = 0) has status 1 everywhere"))
        self.upper = self.lower = None
        self.cell_rho, self.cell_upper, self.cell_lower, self.cell_status = _cells(
            group, where, "rho_cells", "cell_upper", "cell_lower", "cell_status", "cell_kind")
        # Schema 2.2: what the fits dominate (required, never defaulted); older
        # tables dominate their inner cells.
        self.dominates = "inner_cells"
        if schema_minor >= 2:
            if "dominates" not in group.attrs:
                raise TableError(f"{where}/@dominates: required attribute is missing")
            self.dominates = _text(group.attrs["dominates"])
            if self.dominates not in ("inner_cells", "outer"):
                raise TableError(f"{where}/@dominates: is '{self.dominates}': must be inner_cells or outer")
        cell_sets = [("certified", self.cell_rho, self.cell_upper, self.cell_lower, self.cell_status)]
        self.outer_rho = self.outer_upper = self.outer_lower = self.outer_status = None
        if self.dominates == "outer":
            self.outer_rho, self.outer_upper, self.outer_lower, self.outer_status = _cells(
                group, where, "outer_rho_cells", "outer_upper", "outer_lower", "outer_status", "outer_kind")
            cell_sets.append(("outer", self.outer_rho, self.outer_upper, self.outer_lower, self.outer_status))
        if self.feasible:
            self.upper = _series(group["upper"])
            self.lower = _series(group["lower"])
            scale = 1.0 + max(np.max(np.abs(self.omega_hi)), np.max(np.abs(self.omega_lo)))
            for kind, cr, cu, cl, cs in cell_sets:
                for side, fit, cert in (("upper", self.upper, cu), ("lower", self.lower, cl)):
                    proven, where_bad = dominates(fit, side == "upper", cr, cert, cs, DOMINATION_SLACK * scale)
                    if not proven:
                        raise TableError(f"{where}/{side}: the {side} fit is not proven on the safe side of its "
                                         f"{kind} cells on rho in [{where_bad[0]!r}, {where_bad[1]!r}]: the table "
                                         "is damaged or was not built by pullbounds-fit")
            probe = np.array([-3.0, -2.0, -1.0, -0.5, 0.5, 1.0, 2.0, 3.0])
            if np.any(self.upper(probe) < self.lower(probe) - DOMINATION_SLACK * scale):
                raise TableError(f"{where}/upper: the upper fit falls below the lower fit")
            self._check_samples(where)

    def _check_samples(self, where):
        """The C++ check_group_invariants: cells certified and spanning the samples,
        samples inside their cells, fits on the safe side of their own samples."""
        if np.any(self.cell_status != 0):
            raise TableError(f"{where}/cell_status: a cell that is not certified in a feasible class")
        if abs(self.cell_rho[0] - self.rho[0]) > RHO_SLACK or abs(self.cell_rho[-1] - self.rho[-1]) > RHO_SLACK:
            raise TableError(f"{where}/rho_cells: the cells do not span the samples' rho range")
        n = len(self.cell_rho) - 1
        i = np.clip(np.searchsorted(self.cell_rho, self.rho, side="left") - 1, 0, n - 1)
        s = np.sin(self.rho)
        up = self.cell_upper[i, 0] + self.cell_upper[i, 1] * s
        lo = self.cell_lower[i, 0] + self.cell_lower[i, 1] * s

        def slack(v):
            return SAMPLE_SLACK * (1.0 + np.abs(v))

        if np.any(self.omega_hi < self.omega_lo - slack(self.omega_lo)):
            raise TableError(f"{where}/omega_hi: a sample with omega_hi below omega_lo")
        if np.any(self.omega_hi > up + slack(up)) or np.any(self.omega_lo < lo - slack(lo)):
            j = int(np.flatnonzero((self.omega_hi > up + slack(up)) | (self.omega_lo < lo - slack(lo)))[0])
            raise TableError(f"{where}/omega_hi: sample {j} (rho = {self.rho[j]!r}) lies outside its certified cell")
        if np.any(self.upper(self.rho) < self.omega_hi - slack(self.omega_hi)) or np.any(
                self.lower(self.rho) > self.omega_lo + slack(self.omega_lo)):
            raise TableError(f"{where}/upper: a fit is on the unsafe side of its own samples")


# The file digest (lib/runtime/internal/pullbounds_internal/h5io.h): a
# 512-byte HDF5 user block holding "pullbounds-file-sha256 <64 hex>\n" over
# every byte after it. Checked before HDF5 parses anything (HDF5 1.10 can
# crash on a damaged header); files without a user block are read as before.
_USER_BLOCK = 512
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_DIGEST_TAG = b"pullbounds-file-sha256 "


def check_file_digest(path):
    """Raises TableError when the file's bytes do not match the digest in its first 512 bytes.
    A file with the HDF5 signature at byte 0 (written before the digest) passes unread."""
    with open(path, "rb") as f:
        if f.read(8) == _HDF5_SIGNATURE:
            return
        f.seek(0)
        data = f.read()
    if not data.startswith(_DIGEST_TAG):
        if data[_USER_BLOCK:_USER_BLOCK + 8] == _HDF5_SIGNATURE:
            raise TableError(f"{path}: damaged: its first 512 bytes do not hold the file digest (a changed or corrupted file)")
        return  # not HDF5 (or not ours): h5py says so
    n = len(_DIGEST_TAG)
    if len(data) <= _USER_BLOCK:
        raise TableError(f"{path}: damaged: truncated inside its first 512 bytes")
    recorded = data[n:n + 64]
    if data[n + 64:n + 65] != b"\n" or recorded != hashlib.sha256(data[_USER_BLOCK:]).hexdigest().encode():
        raise TableError(f"{path}: damaged: its bytes do not match the file digest in its first 512 bytes "
                         "(a changed or corrupted file)")


def sign_file(path):
    """(Re)writes the file digest of a file that has the user block, e.g. after a deliberate edit.
    A file written before the digest (the HDF5 signature at byte 0) is left as it is."""
    with open(path, "rb") as f:
        if f.read(8) == _HDF5_SIGNATURE:
            return
        f.seek(0)
        data = bytearray(f.read())
    if data[_USER_BLOCK:_USER_BLOCK + 8] != _HDF5_SIGNATURE:
        raise TableError(f"{path}: cannot sign: no 512-byte user block before the HDF5 data")
    line = _DIGEST_TAG + hashlib.sha256(bytes(data[_USER_BLOCK:])).hexdigest().encode() + b"\n"
    data[:_USER_BLOCK] = line + b"\0" * (_USER_BLOCK - len(line))
    with open(path, "wb") as f:
        f.write(bytes(data))


class Table:
    def __init__(self, path):
        self.path = path
        if not os.path.exists(path):
            raise TableError(f"{path}: no such file")
        if os.path.isdir(path):
            raise TableError(f"{path}: is a folder, not a file")
        check_file_digest(path)
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise TableError(f"{path}: not an HDF5 file ({e})") from e
        try:
            self._load(f, path)
        except TableError:
            raise
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as e:
            # h5py's errors for unreadable data: a failing fletcher32 or metadata
            # checksum, a damaged object header, a type that cannot be read.
            raise TableError(f"{path}: unreadable ({e})") from e

    def _load(self, f, path):
        with f:
            if _text(f.attrs.get("format", b"")) != "pullbounds-table":
                raise TableError(f"{path}: not a pullbounds table")
            major = int(f.attrs["schema_major"])
            minor = int(f.attrs["schema_minor"])
            if major != SCHEMA_MAJOR:
                raise TableError(f"{path}: schema_major = {major}: this reader supports {SCHEMA_MAJOR}.x")
            if "content_sha256" not in f.attrs:
                raise TableError(f"{path}:/@content_sha256: required attribute is missing")
            stored, actual = _text(f.attrs["content_sha256"]), content_digest(f)
            if stored != actual:
                raise TableError(f"{path}: content digest mismatch (stored {stored[:12]}..., computed {actual[:12]}...): "
                                 "the file was changed after pullbounds-fit wrote it")
            _check_plain_links(f)
            _only_children(f, {"config_text", "objects"})
            if _text(_attr(f, "units")) != UNITS:
                raise TableError(f"{path}:/@units: is not this schema's units string")
            if _text(_attr(f, "conventions")) != CONVENTIONS:
                raise TableError(f"{path}:/@conventions: is not this schema's conventions string")
            self.classes = _text(f.attrs["classes"]).split(",")
            if len(set(self.classes)) != len(self.classes) or "" in self.classes:
                raise TableError(f"{path}:/@classes: a class listed twice (or an empty key)")
            self.config_text = _text(f["config_text"][()])
            if hashlib.sha256(self.config_text.encode("utf-8")).hexdigest() != _text(_attr(f, "config_sha256")):
                raise TableError(f"{path}:/@config_sha256: does not match the embedded config_text "
                                 "(one of them was edited)")
            self.entries = {}
            for name, og in f["objects"].items():
                where = f"{path}:{og.name}"
                verts = _finite(og, "outline_vertices")
                offsets = og["outline_offsets"][:]
                if (verts.ndim != 2 or verts.shape[1] != 2 or offsets.ndim != 1 or len(offsets) < 2
                        or offsets[0] != 0 or offsets[-1] != len(verts) or np.any(np.diff(offsets) < 3)):
                    raise TableError(f"{where}/outline_offsets: must start at 0, end at the vertex count and give "
                                     "polygons of at least 3 vertices")
                support = _finite(og, "support")
                if support.ndim != 2 or support.shape[1] != 2 or len(support) == 0:
                    raise TableError(f"{where}/support: expected (N, 2) support points, N >= 1")
                obj_contacts, obj_cops = _finite(og, "contacts"), _finite(og, "cops")
                if obj_contacts.ndim != 2 or obj_contacts.shape[1] != 2 or obj_cops.shape != obj_contacts.shape \
                        or len(obj_contacts) == 0:
                    raise TableError(f"{where}/contacts: expected (K, 2) contacts and cops, K >= 1")
                K = len(obj_contacts)
                _only_children(og, {"contacts", "cops", "outline_offsets", "outline_vertices", "support"}
                               | {f"contact_{k:03d}" for k in range(K)})
                contacts = []
                for k in range(K):
                    if f"contact_{k:03d}" not in og:
                        raise TableError(f"{where}/contact_{k:03d}: missing (the object has {K} contacts)")
                    cg = og[f"contact_{k:03d}"]
                    cwhere = f"{path}:{cg.name}"
                    contact, cop = _finite(cg, "contact"), _finite(cg, "cop")
                    if contact.shape != (2,) or not np.array_equal(contact, obj_contacts[k]):
                        raise TableError(f"{cwhere}/contact: differs from the object's contacts[{k}]")
                    if cop.shape != (2,) or not np.array_equal(cop, obj_cops[k]):
                        raise TableError(f"{cwhere}/cop: differs from the object's cops[{k}]")
                    rho = _finite(cg, "rho")
                    if rho.ndim != 1 or len(rho) < 2 or np.any(np.diff(rho) <= 0) or \
                            rho[0] < -np.pi - RHO_SLACK or rho[-1] > np.pi + RHO_SLACK:
                        raise TableError(f"{cwhere}/rho: must increase strictly within [-pi, pi]")
                    _only_children(cg, {"contact", "cop", "rho"} | set(self.classes))
                    for key in self.classes:
                        if key not in cg:
                            raise TableError(f"{cwhere}/{key}: missing class group")
                    contacts.append({
                        "contact": contact, "cop": cop, "rho": rho,
                        "classes": {key: Curves(cg[key], rho, minor) for key in self.classes},
                    })
                self.entries[name] = {
                    "support": og["support"][:],
                    "outline_vertices": og["outline_vertices"][:],
                    "outline_offsets": og["outline_offsets"][:],
                    "contacts": contacts,
                }

    # The same calls as the extension's pullbounds.Table: objects(),
    # contacts(object), class_keys, curves(object, contact, class_key).
    def objects(self):
        """The objects' names, in the table's order."""
        return list(self.entries)

    def contacts(self, obj):
        """The contacts of an object: (x, y) body frame, m."""
        if obj not in self.entries:
            raise TableError(f"{self.path}: no object '{obj}' (has: {', '.join(self.entries)})")
        return [(float(c["contact"][0]), float(c["contact"][1])) for c in self.entries[obj]["contacts"]]

    @property
    def class_keys(self):
        """The classes as tables key them ('exact', 'fraction_F', 'peshkin'), in the table's order."""
        return list(self.classes)

    def curves(self, obj, contact, class_key):
        """The Curves of one (object, contact index, class); class_key as tables or the CLI spell it."""
        class_key = class_key.replace(":", "_")
        if obj not in self.entries:
            raise TableError(f"{self.path}: no object '{obj}' (has: {', '.join(self.entries)})")
        try:
            return self.entries[obj]["contacts"][contact]["classes"][class_key]
        except (KeyError, IndexError, TypeError) as e:
            raise TableError(f"{self.path}: no curves for {obj}/{contact}/{class_key} (contacts 0.."
                             f"{len(self.entries[obj]['contacts']) - 1}, classes {', '.join(self.classes)})") from e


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
    for name, o in t.entries.items():
        print(f"{name}: {len(o['support'])} support points, {len(o['contacts'])} contacts")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
