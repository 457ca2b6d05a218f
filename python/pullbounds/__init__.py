"""pullbounds: guaranteed bounds on how fast a pulled object rotates.

Units everywhere: metres, radians; omega in radians per metre of contact
travel, counter-clockwise positive (docs/theory.md §2 in the repository).

- Table.open(path) loads a certified bound table (shipped_table("acrylic")
  gives a shipped one); t.curves(object, contact, class_key) its bounds.
- Object(outline, ...) is a new object: bounds(), curves() online,
  save_table() writes a certified table of it.
- propagate() integrates guaranteed orientation bounds along a path; plan()
  plans a pull that provably reaches a goal, from a table or an Object.
- read_table is the h5py reader (numpy and h5py only, no extension needed).
"""
from . import _core
from ._core import (EmptyClassError, Curves, Object, PlanResult, Table, TableError, __version__, git_commit,
                    propagate)
from ._data import data_dir, shipped_config, shipped_table
from . import read_table

__all__ = ["Curves", "EmptyClassError", "Object", "PlanResult", "Table", "TableError", "__version__", "data_dir",
           "git_commit", "plan", "propagate", "read_table", "shipped_config", "shipped_table"]


def plan(source, *args, **kwargs):
    """A convergent pull from start to goal (docs/theory.md §7), as pullbounds-plan.

    From a table: plan(table, object, start, goal, workspace=None, *,
    class_key=None (the table's first class), steps=100, d_max=0.01,
    contacts=None (indices), turning_radii=None, weights=None, delta=None,
    lambda_=None, threads=0).

    From an Object, with bounds certified in memory (seconds per contact):
    plan(obj, start, goal, workspace=None, *, contacts=[(x, y), ...] (body
    frame, m; required), class_key="exact", samples=201, and the same
    options).

    start, goal: object poses (x, y, psi): body origin in the world (m) and
    body rotation (rad); workspace: (width, height) of [0, W] x [0, H] (m) or
    None. Returns a PlanResult: status, contact, controls (N, 2: d m, phi
    rad), predicted ((N + 1, 5): s, x, y, lower, upper, the guaranteed
    bounds), cost. Invalid options raise ValueError listing every broken rule.
    """
    if isinstance(source, Object):
        return _core._plan_object(source, *args, **kwargs)
    return _core.plan(source, *args, **kwargs)
