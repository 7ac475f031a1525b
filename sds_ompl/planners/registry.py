"""The planner registry: one name per planner configuration, and how to build it.

SDS schemes are named as in the benchmark (``sds`` is fixed step 0.1 with
refinement on collision; the other ``sds-*`` names are the paper's plain
schemes of Tables 1-2).  Every geometric planner of the OMPL wheel can be
named by its lower-case class name.
"""

import difflib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ompl import base as ob
from ompl import geometric as og

from .irrt import IRRT
from .sds import SDS
from .sds_options import sds_keywords

if TYPE_CHECKING:
    from ..scene.loader import Scene

__all__ = ["PlannerSpec", "PLANNERS", "planner_names", "resolve_planner_name", "make_planner", "register_planner"]


@dataclass(frozen=True)
class PlannerSpec:
    """How to build one named planner.

    Attributes
    ----------
    name : str
    kind : {"sds", "sds-refiner", "irrt", "ompl", "custom"}
    ompl_class : str
        The ``ompl.geometric`` class, for ``kind == "ompl"`` (the planner) and ``"sds-refiner"`` (its seed).
    sds_options : dict
        Settings of :class:`sds_ompl.planners.SDS` by their flat names (see
        :func:`~sds_ompl.planners.sds_options.sds_keywords`; a ``model_step``
        is in energy model units: SDS scales it by the energy's length scale).
    description : str
    factory : callable or None
        ``factory(si, scene) -> ompl.base.Planner``, for ``kind == "custom"`` (:func:`register_planner`).
    """

    name: str
    kind: str
    ompl_class: str = ""
    sds_options: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    factory: Callable[..., ob.Planner] | None = None


#: What makes an SDS the paper's plain scheme: no fallback, no repairs, every obstacle evaluated.
_PLAIN = {"fallback_planner": None, "refinements": 0, "cull": False}
_SDS_SPECS = [
    # sds and sds-smooth are SDS(si, scene) with its own defaults (RRT-Connect as the fallback, DEFAULT_FALLBACK);
    # the paper's schemes and the refiners have no fallback, so that each is what its name says.
    PlannerSpec("sds", "sds", sds_options={},
                description="SDS, fixed step 0.1, coarse to fine (25 then 100 nodes), culled from 12 obstacles on, "
                            "a heavier collision weight near collisions while the path collides, then refining "
                            "RRT-Connect's path if it still collides"),
    PlannerSpec("sds-smooth", "sds", sds_options={"smooth": True},
                description="sds, its exact path shortcut never below its minimum clearance (fewer nodes)"),
    # The paper's schemes search uncut (cull=False), so that their histories record E sweep by sweep (Table 1).
    PlannerSpec("sds-0.1", "sds", sds_options={**_PLAIN, "coarse_nodes": ()},
                description="paper scheme: fixed step 0.1"),
    PlannerSpec("sds-0.01", "sds", sds_options={**_PLAIN, "model_step": 0.01, "coarse_nodes": ()},
                description="paper scheme: fixed step 0.01"),
    PlannerSpec("sds-var", "sds", sds_options={**_PLAIN, "variable_step": True, "coarse_nodes": ()},
                description="paper scheme: variable step, eq. (9), delta_0 = 0.1"),
    # Table 2's node-reduction row read as Algorithm 1 on top of the variable step, the scheme the paper compares
    # it with: it avoids the cuboid and beats variable step's energy, as Table 2 says. The reading on the fixed
    # step matches only the row's 80 iterations and ends inside the cuboid (README, Tables 1-2).
    PlannerSpec("sds-reduce", "sds", sds_options={**_PLAIN, "node_reduction": True, "variable_step": True},
                description="paper scheme: path node reduction, Algorithm 1, on the variable step"),
    PlannerSpec("sds-reduce-fixed", "sds", sds_options={**_PLAIN, "node_reduction": True},
                description="path node reduction, Algorithm 1, on the fixed step 0.1 (the other reading)"),
    PlannerSpec("irrt", "irrt", description="the paper's comparison planner: improved RRT (sds_ompl.irrt)"),
]
_OMPL_CLASSES = [
    "RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "AORRTC", "PRM", "PRMstar",
    "FMT", "BFMT", "KPIECE1", "BKPIECE1", "LBKPIECE1",
]
PLANNERS: dict[str, PlannerSpec] = {spec.name: spec for spec in _SDS_SPECS}
PLANNERS.update(
    {name.lower(): PlannerSpec(name.lower(), "ompl", ompl_class=name, description=f"OMPL {name}")
     for name in _OMPL_CLASSES if hasattr(og, name)}
)
# SDS as a refiner of every OMPL planner's path: sds-rrtconnect, sds-rrt, ...  (An asymptotically optimal seed
# planner such as RRT* plans until the termination condition fires, so its refiner does too.)  AORRTC is left
# out: as a seed it crashes the process in the OMPL 2.0.1 wheel.
PLANNERS.update(
    {f"sds-{name.lower()}": PlannerSpec(
        f"sds-{name.lower()}", "sds-refiner", ompl_class=name,
        description=f"SDS refining OMPL {name}'s path (returned only if valid and of no higher energy)")
     for name in _OMPL_CLASSES if hasattr(og, name) and name != "AORRTC"}
)


def planner_names() -> list[str]:
    """list of str: every registered name."""
    return list(PLANNERS)


def _spelling_key(name: str) -> str:
    """The name with case, hyphens, underscores and spaces dropped: ``RRT-Connect`` and ``rrt_connect`` are
    ``rrtconnect``."""
    return "".join(character for character in name.lower() if character not in "-_ ")


def resolve_planner_name(name: str) -> str:
    """str: the registry name a user's spelling means.

    The registry name itself, OMPL's own class name (``RRTConnect``), or any spelling of one name that differs
    only in case, hyphens, underscores or spaces (``RRT-Connect``, ``SDS``).

    Raises
    ------
    ValueError
        For a name that means none or several, suggesting the closest registered names (``did you mean
        rrtconnect?``).
    """
    if name in PLANNERS:
        return name
    by_key: dict[str, list[str]] = {}
    for registered in PLANNERS:
        by_key.setdefault(_spelling_key(registered), []).append(registered)
    for spec in PLANNERS.values():  # OMPL's class names: RRTstar, KPIECE1, ...
        if spec.kind == "ompl" and spec.name not in by_key.setdefault(_spelling_key(spec.ompl_class), []):
            by_key[_spelling_key(spec.ompl_class)].append(spec.name)
    matches = by_key.get(_spelling_key(name), [])
    if len(matches) == 1:
        return matches[0]
    if matches:
        raise ValueError(f"planner {name!r} could mean {' or '.join(matches)}; give the name exactly")
    close = difflib.get_close_matches(name.lower(), list(PLANNERS), n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(close)}?" if close else f"; expected one of {', '.join(PLANNERS)}"
    raise ValueError(f"unknown planner {name}{hint}")


def register_planner(
    name: str, factory: "Callable[[ob.SpaceInformation, Scene], ob.Planner]", description: str = ""
) -> PlannerSpec:
    """Add a planner of your own to the registry, so ``bench``, ``plan`` and the harness can name it.

    Parameters
    ----------
    name : str
        Its registry name (not taken yet); the planner built is renamed to it.
    factory : callable
        ``factory(si, scene)`` returns a fresh ``ompl.base.Planner`` (a C++ planner or a Python subclass)
        for the space information ``si`` of the scene ``scene``.
    description : str

    Returns
    -------
    spec : PlannerSpec

    Notes
    -----
    The harness runs planners in worker processes: register them in a module that a campaign names in
    ``Campaign(plugins=[...])`` (``sds-ompl bench --plugin MODULE``), so each worker registers them too.
    """
    if name in PLANNERS:
        raise ValueError(f"planner name {name!r} is taken")
    if not callable(factory):
        raise TypeError(f"factory of {name!r} must be callable, got {type(factory).__name__}")
    spec = PlannerSpec(name, "custom", description=description or f"{name} (registered)", factory=factory)
    PLANNERS[name] = spec
    return spec


def make_planner(name: str, si: ob.SpaceInformation, scene: "Scene", **sds_overrides: Any) -> ob.Planner:
    """Build a registered planner.

    Parameters
    ----------
    name : str
        A key of :data:`PLANNERS`, or a spelling :func:`resolve_planner_name` knows (``RRTConnect``).
    si : ompl.base.SpaceInformation
    scene : sds_ompl.scene.Scene
        Its obstacles and ``energy:`` section are SDS's energy.
    **sds_overrides
        SDS keyword arguments that replace the spec's (``None`` values are ignored); a
        ``step`` is in scene units.

    Returns
    -------
    planner : ompl.base.Planner
    """
    spec = PLANNERS[resolve_planner_name(name)]
    if spec.kind == "ompl":
        planner = getattr(og, spec.ompl_class)(si)
        planner.setName(spec.name)
        return planner
    if spec.kind == "irrt":
        return IRRT(si, name=spec.name)
    if spec.kind == "custom":
        assert spec.factory is not None  # register_planner gives every custom spec its factory
        planner = spec.factory(si, scene)
        planner.setName(spec.name)
        return planner
    options = dict(spec.sds_options)
    if spec.kind == "sds-refiner":
        options["seed_planner"] = getattr(og, spec.ompl_class)(si)
        options["fallback_planner"] = None
    options.update({key: value for key, value in sds_overrides.items() if value is not None})
    return SDS(si, scene, name=spec.name, **sds_keywords(**options))
