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
streams).  A planner instance is built right after a re-seed with a seed of its own (the campaign's,
the scene's, the planner's), so the generators it owns from construction (RRT's goal-bias coin, say)
start alike wherever it is built; each run then re-seeds the generator with the run's own seed and
clears the planner, as OMPL's loop does between runs, so the samplers the planner allocates after
``clear()`` are the run's own.  An owned generator goes on across the instance's runs, and the runs of
one planner on one scene always run in order on one instance, so the rows do not depend on other
scenes, their order, ``resume`` or the worker (a run after a worker restarts, on a hang or a crash,
starts a fresh instance).  The space information is set up once per scene, after a re-seed of its own,
because its sanity checks and the default projection's cell sizes (KPIECE's grid) draw from the
generator.  Reusing the planner, rather than building one
per run, keeps first-solve allocations out of the times, as in OMPL's loop (a fresh RRT-Connect per
run measured 0.068 ms against 0.012 ms on the arm's cylinder scene), and each instance makes one untimed
warm-up solve before its first run.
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
from ..planners.base import PythonPlanner
from ..planners.problem import array_to_path, path_to_array, scene_setup
from ..planners.registry import make_planner
from ..query import STATUS_CODES, measure_path, scoring_params, warm_up

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable

    from ..scene.loader import Scene

__all__ = ["WARM_UP_LIMIT", "WARM_UP_SOLVES", "run_seed", "reseed_ompl", "resident_megabytes", "SceneRunner"]

#: Seconds of the untimed solves each planner instance makes before its first timed run (each at most the
#: time limit): a first solve pays for allocations and cold caches that the runs after it do not.
WARM_UP_LIMIT = 0.1
#: Most untimed warm-up solves of a planner instance, within WARM_UP_LIMIT seconds in all.
WARM_UP_SOLVES = 8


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


_STATM: dict[int, int] = {}  # pid -> an open descriptor of /proc/self/statm (a forked child opens its own)


def resident_megabytes() -> float:
    """float: this process's resident memory in MB (OMPL's ``getProcessMemoryUsage``); 0 where unknown."""
    # Read after every run: one pread of a descriptor kept open, rather than opening the file each time,
    # which made the next sub-millisecond SDS solve about 8 % slower.
    try:
        descriptor = _STATM.get(os.getpid())
        if descriptor is None:
            descriptor = _STATM[os.getpid()] = os.open("/proc/self/statm", os.O_RDONLY)
        pages = int(os.pread(descriptor, 128, 0).split()[1])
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
    """One scene's OMPL setup and planners, built once, and its runs, each with its own seed.

    Parameters
    ----------
    scene : sds_ompl.scene.Scene
    time_limit : float
        Seconds per run.
    simplify : bool
        Also measure each path after OMPL's ``PathSimplifier``.
    seed : int
        The campaign seed: a planner is built right after OMPL's generator is re-seeded with
        ``run_seed(seed, scene, planner, -1)``, so the generators it owns from construction (RRT's
        goal-bias coin) do not depend on what ran before it.
    """

    def __init__(self, scene: "Scene", time_limit: float, simplify: bool = True, seed: int = 1):
        self.scene = scene
        self.time_limit = float(time_limit)
        self.simplify = bool(simplify)
        self.seed = int(seed)
        self.setup, self.checker = scene_setup(scene)
        self.si = self.setup.getSpaceInformation()
        warm_up(scene, self.checker)
        # its sanity checks and the default projection's cell sizes draw from OMPL's generator: seeded too
        reseed_ompl(run_seed(self.seed, scene.name, "", -1))
        self.si.setup()
        self.memory_at_start = resident_megabytes()
        self._planners: dict[str, ob.Planner] = {}
        self._warm: set[str] = set()
        self._current: str | None = None

    def planner(self, name: str):
        """ompl.base.Planner: the scene's one instance of a registered planner, built on first use."""
        if name not in self._planners:
            reseed_ompl(run_seed(self.seed, self.scene.name, name, -1))
            self._planners[name] = make_planner(name, self.si, self.scene)
        return self._planners[name]

    def _use(self, name):
        planner = self.planner(name)
        if self._current != name:
            self.setup.setPlanner(planner)
            self.setup.setup()  # some parameters (RRT-Connect's range) take their values in setup()
            self._current = name
        return planner

    def describe(self, planners: "Iterable[str]") -> dict[str, Any]:
        """What OMPL's log says of the setup and of each planner (built here, the instances the runs use).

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
            try:
                planner = self._use(name)
            except Exception as error:  # its runs will say so, one crash each
                described[name] = {"common": {}, "error": f"{type(error).__name__}: {error}"}
                continue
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

    def solve(
        self,
        planner_name: str,
        run: int,
        seed: int,
        notify: "Callable[[str], Any] | None" = None,
    ) -> dict[str, Any]:
        """One timed solve and what must be read before the next one; :meth:`measure` finishes the record.

        Parameters
        ----------
        planner_name : str
        run : int
            Its index.
        seed : int
            The run's seed (:func:`run_seed`); IRRT's own generator is seeded with it too.
        notify : callable or None
            Called with ``"start"`` just before the solve (and before the instance's untimed warm-up solve,
            :data:`WARM_UP_LIMIT`, on its first run) and ``"solved"`` just after it.

        Returns
        -------
        solved : dict
            ``planner``, ``run``, ``seed``, ``properties`` (OMPL's run properties: ``"name TYPE"`` -> string),
            ``path`` ((m, 3) float or None), ``iterations``, ``crashed`` (a Python planner reported a crash,
            or raised: then ``error`` says what) and ``params`` (the energy that scores the path).
        """
        setup = self.setup
        try:
            planner = self._use(planner_name)
            if planner_name not in self._warm:  # the first solve of an instance is cold: not counted
                if notify is not None:
                    notify("start")
                # Several short solves, not one: the first few solves of a fresh worker run slower (caches,
                # branch predictors), by 30-100 % for sub-millisecond SDS solves; WARM_UP_LIMIT bounds the lot.
                warm_until = time.perf_counter() + WARM_UP_LIMIT
                for _ in range(WARM_UP_SOLVES):
                    setup.clear()
                    left = warm_until - time.perf_counter()
                    setup.solve(ob.timedPlannerTerminationCondition(max(1e-3, min(self.time_limit, left))))
                    if time.perf_counter() >= warm_until:
                        break
                self._warm.add(planner_name)
            reseed_ompl(seed)
            if isinstance(planner, PythonPlanner):
                planner.reseed(int(seed))
            setup.clear()
            if notify is not None:
                notify("start")
            started = time.perf_counter()
            status = setup.solve(ob.timedPlannerTerminationCondition(self.time_limit))
            elapsed = time.perf_counter() - started
        except Exception as error:  # a planner of one's own that raises, or a factory that does
            if notify is not None:
                notify("solved")
            return {"planner": planner_name, "run": int(run), "seed": int(seed), "path": None, "iterations": None,
                    "properties": {"status ENUM": str(STATUS_CODES["crash"]), "solved BOOLEAN": "0"}, "crashed": True,
                    "params": None, "error": f"{type(error).__name__}: {error}"}
        if notify is not None:
            notify("solved")
        # Only what the next solve would overwrite is read here; the rest waits for measure() (it says why).
        code = getattr(status.getStatus(), "value", status.getStatus())
        pdef = setup.getProblemDefinition()
        properties = {
            "time REAL": repr(float(elapsed)),
            "memory REAL": repr(max(0.0, resident_megabytes() - self.memory_at_start)),
            "status ENUM": str(int(code)),
            "solved BOOLEAN": str(int(setup.haveExactSolutionPath())),
        }
        path = None
        if setup.haveSolutionPath():
            path = path_to_array(setup.getSolutionPath(), self.si.getStateDimension())
            properties["approximate solution BOOLEAN"] = str(int(pdef.hasApproximateSolution()))
            properties["solution difference REAL"] = repr(float(pdef.getSolutionDifference()))
        # A Python planner says its own size (SDS: its returned path as a chain; filling a PlannerData between
        # solves made the next solves about 5 % slower); IRRT answers None and gets OMPL's empty default.
        size = planner.graph_size() if isinstance(planner, PythonPlanner) else None
        if size is None:
            data = ob.PlannerData(self.si)
            planner.getPlannerData(data)
            size = data.numVertices(), data.numEdges()
        vertices, edges = size
        iterations = planner.iterations if isinstance(planner, PythonPlanner) else vertices
        properties["graph states INTEGER"] = str(vertices)
        properties["graph motions INTEGER"] = str(edges)
        return {
            "planner": planner_name, "run": int(run), "seed": int(seed), "properties": properties, "path": path,
            "iterations": iterations, "crashed": bool(getattr(planner, "last_error", None)),
            "params": scoring_params(planner, self.scene),
        }

    def measure(self, solved: dict[str, Any], save_path: Path | None = None) -> dict[str, Any]:
        """The record of a solve: :func:`~sds_ompl.query.measure_path` of its path, the path saved.

        Measuring after a planner's runs, not between them, keeps the solves' caches as warm as in a plain
        loop of solves: measuring the arm scene's path between runs (its arm check touches much memory)
        made RRT-Connect's next solve 0.078 ms instead of 0.012 ms.

        Parameters
        ----------
        solved : dict
            From :meth:`solve`.
        save_path : Path or None
            Where to write the path (CSV ``x,y,z``), if any.

        Returns
        -------
        record : dict
            ``planner``, ``run``, ``seed``, ``properties`` and ``measured`` (the measurement without the
            path; ``status`` ``crash`` with an ``error`` when the planner or the measurement raised).
        """
        if solved.get("error"):
            return {key: solved[key] for key in ("planner", "run", "seed", "properties")} | {
                "measured": {"status": "crash", "error": solved["error"]}}
        reseed_ompl(solved["seed"])  # the simplifier's generator is the run's too
        properties = dict(solved["properties"])
        if solved["path"] is not None:
            properties.update(self._path_properties(solved["path"]))
        try:
            measured = {"iterations": solved["iterations"],
                        **measure_path(self.scene, solved["path"], solved["params"],
                                       self.si if self.simplify else None)}
            if solved["crashed"]:
                measured["status"] = "crash"
            path = measured.pop("path", None)
            if save_path is not None and path is not None:
                save_path.parent.mkdir(parents=True, exist_ok=True)
                write_points_csv(save_path, path)
        except Exception as error:
            measured = {"status": "crash", "error": f"{type(error).__name__}: {error}"}
        measured = {key: value for key, value in measured.items()
                    if not (isinstance(value, float) and not math.isfinite(value))}
        return {key: solved[key] for key in ("planner", "run", "seed")} | {"properties": properties,
                                                                         "measured": measured}

    def _path_properties(self, points):
        """OMPL's per-run properties of a solution path, named and typed as ``ompl::tools::Benchmark`` names them."""
        path = array_to_path(self.si, points)
        space = self.si.getStateSpace()
        factor = space.getValidSegmentCountFactor()
        correct = path.check()
        space.setValidSegmentCountFactor(factor * 4)
        correct_strict = path.check()
        space.setValidSegmentCountFactor(factor)
        return {
            "solution length REAL": repr(float(path.length())),
            "solution smoothness REAL": repr(float(path.smoothness())),
            "solution clearance REAL": repr(float(path.clearance())),
            "solution segments INTEGER": str(path.getStateCount() - 1),
            "correct solution BOOLEAN": str(int(correct)),
            "correct solution strict BOOLEAN": str(int(correct_strict)),
        }
