# Type stubs of the extension pullbounds._core (python/*_bindings.cpp).
# Units: metres, radians; omega in rad per metre of contact travel (CCW positive).
from typing import List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
git_commit: str

Rho = Union[float, npt.ArrayLike]
Point = Tuple[float, float]
Pose = Tuple[float, float, float]

class TableError(RuntimeError): ...
class EmptyClassError(ValueError): ...

class Curves:
    @overload
    def upper(self, rho: float) -> float: ...
    @overload
    def upper(self, rho: npt.ArrayLike) -> np.ndarray: ...
    @overload
    def lower(self, rho: float) -> float: ...
    @overload
    def lower(self, rho: npt.ArrayLike) -> np.ndarray: ...
    @overload
    def certified_upper(self, rho: float) -> float: ...
    @overload
    def certified_upper(self, rho: npt.ArrayLike) -> np.ndarray: ...
    @overload
    def certified_lower(self, rho: float) -> float: ...
    @overload
    def certified_lower(self, rho: npt.ArrayLike) -> np.ndarray: ...
    @property
    def rho(self) -> np.ndarray: ...  # rad
    @property
    def omega_lo(self) -> np.ndarray: ...  # rad/m
    @property
    def omega_hi(self) -> np.ndarray: ...  # rad/m
    @property
    def feasible(self) -> bool: ...
    @property
    def class_key(self) -> str: ...
    @property
    def contact(self) -> Point: ...  # body frame, m
    @property
    def cop(self) -> Point: ...  # body frame, m
    @property
    def cell_rho(self) -> np.ndarray: ...  # rad
    @property
    def dominates(self) -> str: ...  # "inner_cells" or "outer"
    @property
    def outer_cell_rho(self) -> np.ndarray: ...  # rad
    @property
    def n_points(self) -> int: ...

class Table:
    @staticmethod
    def open(path: str) -> "Table": ...
    def objects(self) -> list[str]: ...
    def contacts(self, object: str) -> list[Point]: ...
    def curves(self, object: str, contact: int, class_key: str) -> Curves: ...
    @property
    def class_keys(self) -> list[str]: ...
    @property
    def path(self) -> str: ...
    @property
    def schema(self) -> Tuple[int, int]: ...
    @property
    def git_commit(self) -> str: ...
    @property
    def config_name(self) -> str: ...

class PlanResult:
    status: str  # "planned", "no_plan_inside_workspace", "no_feasible_contact", "no_collision_free_plan", "cannot_guarantee"
    message: str
    contact: Optional[int]
    controls: np.ndarray  # (N, 2): d (m), phi (rad)
    predicted: np.ndarray  # (N + 1, 5): s, x, y, lower, upper (m, m, m, rad, rad)
    cost: float
    predicted_cost: float
    theta_target: float  # rad
    dubins_word: str
    ddp_status: str
    planning_ms: float
    contacts_planned: int
    method: str  # "ddp", "sst" or "sst+ddp"
    clearance: str  # "clear" or which segment may touch which obstacle
    goal_deviation_deg: float  # guaranteed max |theta - goal| at the end
    footprints: List[List[Tuple[np.ndarray, float]]]  # per segment: (hull (n, 2), radius), m
    def usable(self) -> bool: ...

class Object:
    def __init__(self, outline: npt.ArrayLike, grid_spacing: float = 0.004,
                 cop: Union[str, Point, Tuple[str, float]] = "centroid", peshkin_grid_spacing: float = 0.005) -> None: ...
    def support_points(self) -> np.ndarray: ...  # (n, 2), m
    def cop(self, contact: Point) -> Point: ...
    def advice(self, contact: Point) -> str: ...
    @property
    def centroid(self) -> Point: ...
    @overload
    def bounds(self, contact: Point, rho: float, cls: str = "exact", *, threads: int = 0,
               tolerance: float = 1e-10) -> Tuple[float, float]: ...
    @overload
    def bounds(self, contact: Point, rho: npt.ArrayLike, cls: str = "exact", *, threads: int = 0,
               tolerance: float = 1e-10) -> Tuple[np.ndarray, np.ndarray]: ...
    def curves(self, contact: Point, cls: str = "exact", *, samples: int = 201, threads: int = 0) -> Curves: ...
    def save_table(self, path: str, contacts: Sequence[Point], classes: Sequence[str] = ("exact",), *,
                   samples: int = 201, name: str = "object", check_factor: int = 4, fit_tolerance: float = 0.02,
                   max_order: int = 30, threads: int = 0) -> dict: ...

def propagate(curves: Curves, contact_xy: Point, bounds: Tuple[float, float], path: npt.ArrayLike,
              tolerance: float = 1e-7, rates: str = "certified") -> np.ndarray: ...

def plan(table: Table, object: str, start: Pose, goal: Pose, workspace: Optional[Tuple[float, float]] = None, *,
         class_key: Optional[str] = None, steps: int = 100, d_max: float = 0.01,
         contacts: Optional[Sequence[int]] = None, turning_radii: Optional[Sequence[float]] = None,
         weights: Optional[Sequence[float]] = None, delta: Optional[Sequence[float]] = None,
         lambda_: Optional[float] = None, threads: int = 0, obstacles: Optional[Sequence[npt.ArrayLike]] = None,
         finger_radius: float = 0.0, goal_tolerance_deg: Optional[float] = None) -> PlanResult: ...

def _plan_object(object: Object, start: Pose, goal: Pose, workspace: Optional[Tuple[float, float]] = None, *,
                 contacts: Sequence[Point], class_key: str = "exact", samples: int = 201, steps: int = 100,
                 d_max: float = 0.01, turning_radii: Optional[Sequence[float]] = None,
                 weights: Optional[Sequence[float]] = None, delta: Optional[Sequence[float]] = None,
                 lambda_: Optional[float] = None, threads: int = 0) -> PlanResult: ...
