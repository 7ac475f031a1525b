"""One benchmark run in this process: its own seed, a solve timed without a timer thread, OMPL's run properties.

Why the harness does not call ``ompl.tools.Benchmark``: OMPL's benchmark loop calls
``planner->solve(ptc, 0.1)``, which wraps the termination condition in a thread that evaluates it
periodically, sleeping in steps of about 1 ms, and joins that thread before ``solve`` returns, inside
the time it records.  That adds up to 1 ms to every run (and the planner runs in a thread of its own,
so each Python callback also waits for the interpreter lock), which the Python bindings cannot change.
This module runs the loop itself, with the thread-free ``timedPlannerTerminationCondition``, and
records the properties OMPL's loop records under OMPL's names, so :mod:`sds_ompl.bench.ompl_log` can
write OMPL's log format.

Seeds: OMPL draws each random generator's seed from one process-wide seed generator.
``RNG.setSeed`` re-seeds that generator (OMPL warns that generators created earlier keep their
streams), so a run that re-seeds it and then builds a fresh planner, whose samplers and generators are
all created afterwards, draws the same numbers wherever and after whatever it runs.  The space
information is set up once per scene before any run, because its sanity checks draw from the
generator the first time.
"""

import hashlib
import itertools
import math
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ompl import base as ob
from ompl import util as ou

from ..files import write_points_csv
from ..planners.irrt import IRRT
from ..planners.problem import scene_setup
from ..planners.registry import make_planner
from .query import measure_run, warm_up

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable

    from ..scene.loader import Scene

__all__ = ["run_seed", "reseed_ompl", "resident_megabytes", "SceneRunner"]


def run_seed(seed: int, scene_name: str, planner: str, run: int) -> int:
    """int: a run's own OMPL seed, in 1 .. 2**31 - 1, from the campaign seed, the scene, the planner and the run.

    So a run draws the same numbers whether its scene runs alone, after others, resumed, in any worker or on
    any Dask worker.
    """
    digest = hashlib.sha256(f"{int(seed)}:{scene_name}:{planner}:{int(run)}".encode()).digest()
    return int.from_bytes(digest[:4], "big") % (2**31 - 1) + 1


def reseed_ompl(seed: int) -> None:
    """Re-seed OMPL's seed generator (see the module text), without OMPL's warning about earlier generators."""
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed))
    finally:
        ou.setLogLevel(level)


def resident_megabytes() -> float:
    """float: this process's resident memory in MB (OMPL's ``getProcessMemoryUsage``); 0 where unknown."""
    try:
        pages = int(Path("/proc/self/statm").read_text().split()[1])
    except (OSError, ValueError, IndexError):
        return 0.0
    return pages * os.sysconf("SC_PAGE_SIZE") / (1024.0 * 1024.0)


def _declared_parameters(text: str) -> dict[str, str]:
    """The ``name = value`` lines of an OMPL ``printSettings()`` text."""
    parameters = {}
    for line in (text or "").splitlines():
        name, equals, value = line.partition(" = ")
        if equals and " " not in name.strip():
            parameters[name.strip()] = value.strip()
    return parameters


def _format_setting(value):
    if isinstance(value, bool):
        return str(int(value))
    return "none" if value is None else str(value)


class SceneRunner:
    """One scene's OMPL setup, built once, and its runs, each on a fresh planner with its own seed.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    time_limit : float
        Seconds per run.
    simplify : bool
        Also measure each path after OMPL's ``PathSimplifier``.
    """

    def __init__(self, scene: "Scene", time_limit: float, simplify: bool = True):
        self.scene = scene
        self.time_limit = float(time_limit)
        self.simplify = bool(simplify)
        self.setup, self.checker = scene_setup(scene)
        self.si = self.setup.getSpaceInformation()
        warm_up(scene, self.checker)
        self.si.setup()  # its sanity checks draw from OMPL's seed generator: once, before any run's seed
        self.memory_at_start = resident_megabytes()

    def describe(self, planners: "Iterable[str]") -> dict[str, Any]:
        """What OMPL's log says of the setup and of each planner, from planners built for the purpose.

        Returns
        -------
        description : dict
            ``setup``: ``SimpleSetup.print()`` and the planners' specs; ``planners``: name -> ``common``
            (the planner's and the space information's declared parameters, and a Python planner's
            :meth:`settings`, by name, as strings).
        """
        setup_text = self.setup.print() or ""
        # the space information's declared parameters, listed in the setup's text (its printSettings prints)
        declared = setup_text.partition("Declared parameters:\n")[2]
        space_parameters = _declared_parameters("\n".join(itertools.takewhile(lambda line: " = " in line,
                                                                                declared.splitlines())))
        specs, described = [], {}
        for name in planners:
            planner = make_planner(name, self.si, self.scene)
            self.setup.setPlanner(planner)
            self.setup.setup()  # some parameters (RRT-Connect's range) take their values in setup()
            common = {**_declared_parameters(planner.printSettings()), **space_parameters}
            text = planner.printProperties() or ""
            settings = planner.settings() if callable(getattr(planner, "settings", None)) else None
            if settings is not None:
                # The wheel binds neither params() nor getSpecs() for Python planners: say what they are.
                common.update({key: _format_setting(value) for key, value in settings.items()})
                text = "\n".join(
                    "Reports approximate solutions: Yes" if line.startswith("Reports approximate solutions:")
                    else "Aware of the following parameters: " + " ".join(settings)
                    if line.startswith("Aware of the following parameters:") else line
                    for line in text.splitlines()
                ) + "\n"
            specs.append(text)
            described[name] = {"common": common}
        setup_text += "\nProperties of benchmarked planners:\n" + "".join(specs)
        return {"setup": setup_text, "planners": described}

    def run(
        self,
        planner_name: str,
        run: int,
        seed: int,
        save_path: Path | None = None,
        notify: "Callable[[str], Any] | None" = None,
    ) -> dict[str, Any]:
        """One run.

        Parameters
        ----------
        planner_name : str
        run : int
            Its index (IRRT's own generator is seeded with ``seed`` too).
        seed : int
            The run's seed (:func:`run_seed`).
        save_path : Path or None
            Where to write the path (CSV ``x,y,z``), if any.
        notify : callable or None
            Called with ``"start"`` just before the solve and ``"solved"`` just after it.

        Returns
        -------
        record : dict
            ``planner``, ``run``, ``seed``, ``properties`` (OMPL's run properties: ``"name TYPE"`` -> string)
            and ``measured`` (:func:`~sds_ompl.bench.query.measure_run` without the path; with ``error``
            when the measurement raised).
        """
        setup = self.setup
        reseed_ompl(seed)
        planner = make_planner(planner_name, self.si, self.scene)
        if isinstance(planner, IRRT):
            planner.seed = int(seed)
        setup.setPlanner(planner)
        setup.setup()
        setup.clear()
        if notify is not None:
            notify("start")
        started = time.perf_counter()
        status = setup.solve(ob.timedPlannerTerminationCondition(self.time_limit))
        elapsed = time.perf_counter() - started
        if notify is not None:
            notify("solved")
        properties = self._properties(planner, status, elapsed)
        try:
            measured = measure_run(self.scene, setup, planner, simplify=self.simplify)
            path = measured.pop("path", None)
            if save_path is not None and path is not None:
                save_path.parent.mkdir(parents=True, exist_ok=True)
                write_points_csv(save_path, path)
        except Exception as error:
            measured = {"status": "crash", "error": f"{type(error).__name__}: {error}"}
        measured = {key: value for key, value in measured.items()
                    if not (isinstance(value, float) and not math.isfinite(value))}
        return {"planner": planner_name, "run": int(run), "seed": int(seed), "properties": properties,
                "measured": measured}

    def _properties(self, planner, status, elapsed):
        """OMPL's per-run properties, named and typed as ``ompl::tools::Benchmark`` names them."""
        setup, si = self.setup, self.si
        code = getattr(status.getStatus(), "value", status.getStatus())
        properties = {
            "time REAL": repr(float(elapsed)),
            "memory REAL": repr(max(0.0, resident_megabytes() - self.memory_at_start)),
            "status ENUM": str(int(code)),
            "solved BOOLEAN": str(int(setup.haveExactSolutionPath())),
        }
        if setup.haveSolutionPath():
            path, pdef = setup.getSolutionPath(), setup.getProblemDefinition()
            space = si.getStateSpace()
            factor = space.getValidSegmentCountFactor()
            correct = path.check()
            space.setValidSegmentCountFactor(factor * 4)
            correct_strict = path.check()
            space.setValidSegmentCountFactor(factor)
            properties.update({
                "approximate solution BOOLEAN": str(int(pdef.hasApproximateSolution())),
                "solution difference REAL": repr(float(pdef.getSolutionDifference())),
                "solution length REAL": repr(float(path.length())),
                "solution smoothness REAL": repr(float(path.smoothness())),
                "solution clearance REAL": repr(float(path.clearance())),
                "solution segments INTEGER": str(path.getStateCount() - 1),
                "correct solution BOOLEAN": str(int(correct)),
                "correct solution strict BOOLEAN": str(int(correct_strict)),
            })
        data = ob.PlannerData(si)
        fill = getattr(planner, "planner_data", None)  # Python planners cannot override getPlannerData
        (fill if callable(fill) else planner.getPlannerData)(data)
        properties["graph states INTEGER"] = str(data.numVertices())
        properties["graph motions INTEGER"] = str(data.numEdges())
        return properties
