"""What an :class:`~sds_ompl.planners.SDS` is asked to do, in four groups: its energy, its search, its repairs
and its smoothing.

Each group is a frozen dataclass that checks its values when made, so a bad setting fails where it is written,
not at the first solve.  :func:`sds_keywords` turns the flat names of the command line and the registry
(``step=0.01, refinements=0``) into the groups.
"""

import functools
import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from ..core.energy import EnergyParams
from ..core.repair import REPAIRS
from ..core.search_options import SearchOptions
from ..core.smoothing import SCOPES

__all__ = [
    "PAPER_STEP", "SDSEnergy", "SDSRepair", "SDSSearch", "SDSSmoothing", "sds_keywords",
]

#: The paper's step ``delta`` (Section 3.1), in energy model units: 0.1 in its 10-unit workspace.
PAPER_STEP = 0.1


@dataclass(frozen=True)
class SDSEnergy:
    """The energy SDS minimises; a value left at ``None`` comes from the scene's ``energy:`` section (when the
    obstacles are a scene), else from :class:`~sds_ompl.core.energy.EnergyParams`' defaults (the paper's
    calibration), except ``length_scale``, which without a scene is the largest extent of the bounds over 10.

    Parameters
    ----------
    temperature, collision_weight : float or None
        ``T`` and ``w_c`` of the energy.
    nodes : int or None
        Path nodes, start and goal included.
    sphere_exponent : {2, 3} or None
    length_scale : float or None
        State units per energy model unit.
    """

    temperature: float | None = None
    collision_weight: float | None = None
    nodes: int | None = None
    sphere_exponent: int | None = None
    length_scale: float | None = None

    def __post_init__(self) -> None:
        EnergyParams.from_overrides(**self.overrides())  # the values' own checks, now

    def overrides(self) -> dict[str, Any]:
        """dict: the values given (not ``None``), by :class:`~sds_ompl.core.energy.EnergyParams` field name."""
        values = {field.name: getattr(self, field.name) for field in fields(self)}
        return {name: value for name, value in values.items() if value is not None}


@dataclass(frozen=True)
class SDSSearch:
    """How SDS searches: eq. (8)'s step, eq. (9), Algorithm 1, coarse-to-fine levels, limits and culling.

    Parameters
    ----------
    step : float or None
        ``delta`` of eq. (8), or ``delta_0`` of eq. (9), in state-space units; ``None`` is ``model_step``
        times the energy's ``length_scale``.
    model_step : float
        The step in energy model units, used when ``step`` is ``None``: the paper's 0.1, which is 0.1 on the
        paper's scenes, 2 mm on the arm scene (``length_scale: 20``) and 1 % of the largest extent of the
        bounds without a scene.
    variable_step : bool
        Eq. (9).
    step_floor : float or None
        Smallest variable step (default ``step / 10``).
    node_reduction : bool
        Algorithm 1.
    coarse_nodes : sequence of int or None
        Coarse-to-fine levels of a search from the straight line (see
        :class:`~sds_ompl.core.search_options.SearchOptions`): ``None`` is one level at a quarter of the
        nodes (25 of 100), none below 20 nodes or with ``node_reduction``; ``()`` none, the paper's schemes.
        Given paths (``initial_path``, a seed or fallback planner's) are refined at the full count.
    max_iterations : int
        Sweep limit.
    tolerance : float
        Converged when a sweep lowers the total energy by no more than this.
    node_order : {None, "sequential", "red-black"}
        ``None`` is the paper's sequential order with the compiled network (3-D obstacles), red-black with
        any vectorised energy.
    cull : bool or None
        Certified culling with the compiled network and a fixed step (:mod:`sds_ompl.core.culled_sweep`): the
        same moves, each node evaluating only the obstacles that can change its move; the searches'
        histories then hold ``L`` per sweep but not ``C`` or ``E`` (NaN).  ``None``: culling from
        :data:`~sds_ompl.planners.sds.CULL_FROM_OBSTACLES` obstacles on.  Where culling cannot apply (a
        variable step, red-black order, other dimensions, a ``clearance_fn`` or the checker's
        ``clearance()``) ``True`` is ignored; ``SDS.cull`` says what is in force.
    """

    step: float | None = None
    model_step: float = PAPER_STEP
    variable_step: bool = False
    step_floor: float | None = None
    node_reduction: bool = False
    coarse_nodes: Sequence[int] | None = None
    max_iterations: int = 10_000
    tolerance: float = 1e-9
    node_order: str | None = None
    cull: bool | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.model_step, (int, float)) and self.model_step > 0 and np.isfinite(self.model_step)):
            raise ValueError(f"model_step must be > 0, got {self.model_step}")
        if self.cull is not None and not isinstance(self.cull, (bool, np.bool_)):
            raise ValueError(f"cull must be None, True or False, got {self.cull!r}")
        if self.coarse_nodes is not None:
            object.__setattr__(self, "coarse_nodes", tuple(self.coarse_nodes))
        # the core's own checks, now (the levels too: each is checked against node_reduction there)
        self.options(1.0 if self.step is None else self.step, self.coarse_nodes or ())

    def options(self, step: float, coarse_nodes: Sequence[int] = (), cull: bool = False) -> SearchOptions:
        """SearchOptions: the core's options with the step in state units and the levels and culling in force."""
        return SearchOptions(
            step=step, variable_step=bool(self.variable_step), step_floor=self.step_floor,
            node_reduction=bool(self.node_reduction), max_iterations=int(self.max_iterations),
            tolerance=float(self.tolerance), node_order=self.node_order, coarse_nodes=tuple(coarse_nodes),
            cull=bool(cull),
        )


@dataclass(frozen=True)
class SDSRepair:
    """What SDS does when its converged path fails the motion validator (the energy minimum can sit in
    collision, Section 3.1).

    Parameters
    ----------
    refinements : int
        Search on from the path (see ``mode``) up to this many times, while the termination condition
        allows, moving the nodes near the colliding segments first; 0 is the paper's plain scheme.  Without a
        fallback planner, a coarse-to-fine search that still collides is followed by the full-count search
        and its own repairs.
    mode : {"weight", "step"}
        Each repair multiplies the collision weight by
        :data:`~sds_ompl.core.repair.REPAIR_WEIGHT_FACTOR` (4), or halves the step
        (:func:`~sds_ompl.core.repair.search_with_repairs`).
    """

    refinements: int = 4
    mode: str = "weight"

    def __post_init__(self) -> None:
        if not (isinstance(self.refinements, (int, np.integer)) and not isinstance(self.refinements, bool)
                and self.refinements >= 0):
            raise ValueError(f"refinements must be an integer >= 0, got {self.refinements!r}")
        if self.mode not in REPAIRS:
            raise ValueError(f"repair mode must be one of {REPAIRS}, got {self.mode!r}")


@dataclass(frozen=True)
class SDSSmoothing:
    """Shortcuts before and after the search.

    Parameters
    ----------
    scope : {False, "path", "run"}
        Shortcut the exact path before returning it
        (:func:`sds_ompl.core.smoothing.shortcut_keeping_clearance`): ``"path"`` never below the path's own
        minimum clearance, ``"run"`` never nearer to the obstacles than the nodes each shortcut replaces
        (stricter, less smooth); ``True`` is ``"path"``.  Fewer nodes, a shorter and smoother path, no longer
        the energy's minimiser; the run keeps SDS's own as ``unsmoothed_path``.  Needs obstacles in 3-D.
    simplify_seed : bool
        Shortcut a seed planner's path with OMPL's ``PathSimplifier`` (within the termination condition)
        before refining it.  Off by default: a shortcut path usually already sits in a local minimum of the
        energy (it hugs the obstacles' edges), so SDS then seldom moves it.
    """

    scope: bool | str = False
    simplify_seed: bool = False

    def __post_init__(self) -> None:
        scope = self.scope
        if isinstance(scope, (bool, np.bool_)):
            object.__setattr__(self, "scope", "path" if scope else False)
        elif scope not in SCOPES:  # 1 or 0 are refused too: True or False say what they mean
            raise ValueError(f"smoothing scope must be False, True or one of {SCOPES}, got {scope!r}")
        object.__setattr__(self, "simplify_seed", bool(self.simplify_seed))


#: Flat names (those of ``sds-ompl plan`` and the registry) -> (group, field).
_FLAT = {
    **{field.name: ("energy", field.name) for field in fields(SDSEnergy)},
    **{field.name: ("search", field.name) for field in fields(SDSSearch)},
    "refinements": ("repair", "refinements"), "repair": ("repair", "mode"),
    "smooth": ("smoothing", "scope"), "simplify_seed": ("smoothing", "simplify_seed"),
}
_GROUPS = {"energy": SDSEnergy, "search": SDSSearch, "repair": SDSRepair, "smoothing": SDSSmoothing}


def sds_keywords(base: Mapping[str, Any] | None = None, **flat: Any) -> dict[str, Any]:
    """``SDS`` keyword arguments from flat settings.

    Parameters
    ----------
    base : mapping or None
        ``SDS`` keyword arguments to start from (option groups and the planner's other keywords).
    **flat
        Settings by their flat names: the fields of :class:`SDSEnergy` and :class:`SDSSearch`,
        ``refinements`` and ``repair`` (:class:`SDSRepair`'s ``mode``), ``smooth`` and ``simplify_seed``
        (:class:`SDSSmoothing`); any other name (``fallback_planner``, ``seed_planner``, ``initial_path``,
        ``clearance_fn``, ``name``) is passed through.

    Returns
    -------
    keywords : dict
        ``base`` with the groups that the flat settings change replaced.
    """
    keywords = dict(base or {})
    changes: dict[str, dict[str, Any]] = {}
    for name, value in flat.items():
        if name in _FLAT:
            group, field = _FLAT[name]
            changes.setdefault(group, {})[field] = value
        else:
            keywords[name] = value
    for group, values in changes.items():
        keywords[group] = replace(keywords.get(group) or _GROUPS[group](), **values)
    return keywords


def _moved(name: str, read) -> property:
    """A read-only value in force; assigning it says where the setting lives now (never a silent new attribute)."""
    group, field = _FLAT[name]

    def refuse(planner, value):
        raise AttributeError(f"SDS.{name} is read-only: set planner.{group} = "
                             f"dataclasses.replace(planner.{group}, {field}={value!r})")

    return property(read, refuse, doc=f"The {name} in force (set it through ``planner.{group}``).")


#: The old flat settings of ``SDS``, read in force; each refuses assignment with where the setting lives now.
_MOVED = {
    **{name: operator.attrgetter(f"energy_params.{name}")
       for name in ("temperature", "collision_weight", "nodes", "sphere_exponent", "length_scale")},
    **{name: operator.attrgetter(f"search_options.{name}")
       for name in ("variable_step", "node_reduction", "max_iterations", "tolerance", "node_order")},
    "step_floor": operator.attrgetter("search_options.floor"),
    "model_step": operator.attrgetter("search.model_step"),
    "refinements": operator.attrgetter("repair.refinements"),
    "smooth": operator.attrgetter("smoothing.scope"),
    "simplify_seed": operator.attrgetter("smoothing.simplify_seed"),
}


def add_moved_settings(cls):
    """Give ``cls`` (SDS) the old flat settings as :func:`_moved` properties, its own computed ``step``,
    ``coarse_nodes`` and ``cull`` included; returns ``cls``."""
    for name, read in _MOVED.items():
        setattr(cls, name, _moved(name, read))
    for name in ("step", "coarse_nodes", "cull"):
        setattr(cls, name, _moved(name, getattr(cls, name).fget))
    return cls


def misplaced_settings(names) -> TypeError:
    """The error for flat settings given to ``SDS(...)``: which group each belongs to."""
    parts = []
    for name in names:
        if name in _FLAT:
            group, field = _FLAT[name]
            parts.append(f"{name} is {_GROUPS[group].__name__}({field}=...), passed as {group}=")
        else:
            parts.append(f"{name} is not a setting of SDS")
    return TypeError("SDS takes its settings in four groups (energy, search, repair, smoothing): " + "; ".join(parts)
                     + "; or SDS(si, obstacles, **sds_keywords(name=value, ...)) maps flat names onto the groups")


def check_group(value, kind, name):
    if not isinstance(value, kind):
        raise TypeError(f"{name} must be an {kind.__name__}, got {type(value).__name__}")


@functools.lru_cache(maxsize=64)
def core_options(search: SDSSearch, step: float, coarse_nodes: tuple[int, ...], cull: bool) -> SearchOptions:
    return search.options(step, coarse_nodes, cull)
