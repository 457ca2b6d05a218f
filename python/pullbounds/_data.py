"""Where the shipped tables and configs are, wherever the package runs from.

Searched in order: $PULLBOUNDS_DATA_DIR; the package's own data/ folder (a
wheel built by pip carries the tables there); PREFIX/share/pullbounds beside
an installed package (cmake --install); the source tree, for the package in
a build tree (build/python/pullbounds).
"""
import os

_HERE = os.path.dirname(os.path.abspath(__file__))
SHIPPED_TABLES = ("acrylic", "mit")


def _candidates():
    env = os.environ.get("PULLBOUNDS_DATA_DIR")
    if env:
        yield env
    yield os.path.join(_HERE, "data")
    yield os.path.normpath(os.path.join(_HERE, "..", "..", "..", "..", "share", "pullbounds"))
    marker = os.path.join(_HERE, "_source_dir.txt")
    if os.path.isfile(marker):
        with open(marker, encoding="utf-8") as f:
            yield f.read().strip()


def data_dir():
    """The folder holding tables/ and configs/ of this installation (str)."""
    for d in _candidates():
        if os.path.isfile(os.path.join(d, "tables", "acrylic.h5")):
            return d
    raise FileNotFoundError("pullbounds: no shipped tables found (looked in: " + ", ".join(_candidates()) +
                            "); set PULLBOUNDS_DATA_DIR to a folder holding tables/acrylic.h5")


def shipped_table(name):
    """The path of a shipped table: shipped_table("acrylic") or ("mit").

    acrylic: the hardware experiment's plate (75 x 50 mm, 8 contacts, classes
    fraction_0.25 and exact, fits proven for the continuous plate too); mit:
    the 11 MIT pushing-dataset objects (10 contacts each; exact, fraction_0.5,
    peshkin). Works from a build tree, an installed prefix and a pip install.
    """
    if not isinstance(name, str) or name not in SHIPPED_TABLES:
        raise ValueError(f"shipped_table: {name!r} is not a shipped table (have: {', '.join(SHIPPED_TABLES)})")
    return os.path.join(data_dir(), "tables", name + ".h5")


def shipped_config(name):
    """The path of a shipped config (configs/NAME.yaml): "acrylic", "mit", "npods" or "smoke"."""
    path = os.path.join(data_dir(), "configs", f"{name}.yaml") if isinstance(name, str) and name.isidentifier() else ""
    if not path or not os.path.isfile(path):
        raise ValueError(f"shipped_config: {name!r} is not a shipped config")
    return path
