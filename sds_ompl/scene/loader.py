"""Scene files: YAML checked against a JSON Schema, then built into obstacles.

A scene keeps its units (``m`` or ``mm``) and reports them; nothing here
converts between them.  Every problem is raised as :class:`SceneError` naming
the file and the field.
"""

import difflib
import json
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from jsonschema import Draft202012Validator

from ..core.energy import EnergyParams, ObstacleEnergy
from ..errors import MeshWarning, SceneError
from ..geometry.meshes import MESH_SEAM_CLOSURE, convex_pieces, load_mesh_file
from ..geometry.obstacle_geometry import ObstacleGeometry
from ..geometry.shapes import Box, ConvexPolytope, Cylinder, MeshObstacle, Sphere
from ..geometry.transforms import check_unit_quaternion, matrix_to_quaternion, quaternion_to_matrix
from ..wording import counted, vector_text

__all__ = ["Scene", "scene_schema", "load_scene", "scene_from_dict"]

_IDENTITY = (1.0, 0.0, 0.0, 0.0)


#: ``orientation: down``: the tool's z axis along the base's -z (tool2base).
_POINTING_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


class _SceneLoader(yaml.SafeLoader):
    """PyYAML's safe loader with two YAML 1.2 behaviours a scene needs.

    * ``1e3`` and ``1.0e3`` are numbers (PyYAML's YAML 1.1 float pattern wants a dot and a signed
      exponent, so it reads them as strings);
    * a key given twice in one mapping is an error naming the key (PyYAML keeps the last silently).
    """


_SceneLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)?(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


class DuplicateKeyError(yaml.YAMLError):
    """A mapping of a scene file repeats a key."""

    def __init__(self, key, mark):
        super().__init__(f"duplicate key {key!r}")
        self.key, self.problem_mark = key, mark


def _mapping_without_duplicates(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise DuplicateKeyError(key, key_node.start_mark)
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


_SceneLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
    lambda loader, node: _mapping_without_duplicates(loader, node, deep=True),
)


def scene_schema() -> dict[str, Any]:
    """dict: the JSON Schema every scene file is validated against."""
    text = resources.files(__package__).joinpath("scene.schema.json").read_text()
    return json.loads(text)


_VALIDATOR = Draft202012Validator(scene_schema())


@dataclass(frozen=True)
class Scene:
    """A planning problem in 3D.

    Attributes
    ----------
    name : str
    units : {"m", "mm"}
    low, high : (3,) float
        Workspace bounds.
    start, goal : (3,) float
    obstacles : tuple
        :mod:`sds_ompl.geometry.shapes` objects.
    energy_overrides : dict
        The scene's ``energy`` section, for :class:`sds_ompl.core.energy.EnergyParams`.
    source : str
        The file it came from, for messages.
    description : str
    robot : dict or None
        The ``robot`` block: ``model``, ``tool`` (3,) mm, ``orientation`` (3, 3) ``tool2base`` and
        ``tool_radius`` (mm), see :mod:`sds_ompl.robots`.
    """

    name: str
    units: str
    low: np.ndarray
    high: np.ndarray
    start: np.ndarray
    goal: np.ndarray
    obstacles: tuple[Box | Sphere | Cylinder | ConvexPolytope | MeshObstacle, ...] = ()
    energy_overrides: dict[str, Any] = field(default_factory=dict)
    source: str = "<scene>"
    description: str = ""
    robot: dict | None = None

    @cached_property
    def geometry(self) -> ObstacleGeometry:
        """ObstacleGeometry: every layout of the obstacles, each built once on first use."""
        return ObstacleGeometry(self.obstacles)

    @property
    def length_scale(self) -> float:
        """float: scene units per energy model unit (the ``energy:`` section's, default 1)."""
        return float(self.energy_overrides.get("length_scale", 1.0))

    def energy_params(self, **overrides: Any) -> EnergyParams:
        """EnergyParams: the defaults, then the scene's ``energy:`` section, then ``overrides`` (``None`` ignored)."""
        return EnergyParams.from_overrides(self.energy_overrides, **overrides)

    def energy(self, params: EnergyParams | None = None) -> ObstacleEnergy:
        """ObstacleEnergy: the paper's network of this scene, with ``params`` or :meth:`energy_params`."""
        params = params or self.energy_params()
        return ObstacleEnergy(self.geometry.energy_obstacles(params.length_scale), params)

    def to_dict(self) -> dict[str, Any]:
        """dict: the scene as a document of the scene format (valid against :func:`scene_schema`), which
        :func:`scene_from_dict` reads back into an equal scene (with ``base_dir`` the scene file's folder, for
        meshes: their ``file`` stays relative to it).  Boxes are written by centre, size and rotation."""
        document: dict[str, Any] = {"name": self.name, "units": self.units}
        if self.description:
            document["description"] = self.description
        document["bounds"] = {"low": self.low.tolist(), "high": self.high.tolist()}
        document.update(start=self.start.tolist(), goal=self.goal.tolist())
        if self.energy_overrides:
            document["energy"] = dict(self.energy_overrides)
        if self.robot is not None:
            robot = self.robot
            orientation = "down" if np.allclose(robot["orientation"], _POINTING_DOWN) else np.asarray(
                matrix_to_quaternion(robot["orientation"])).tolist()
            document["robot"] = {"model": robot["model"], "tool": np.asarray(robot["tool"]).tolist(),
                                 "orientation": orientation, "tool_radius": float(robot["tool_radius"])}
        document["obstacles"] = [_obstacle_document(obstacle) for obstacle in self.obstacles]
        return document

    def summary(self) -> str:
        """str: a one-line description for ``sds-ompl scene check``."""
        counts: dict[str, int] = {}
        for obstacle in self.obstacles:
            counts[obstacle.kind] = counts.get(obstacle.kind, 0) + 1
        listed = ", ".join(counted(count, kind) for kind, count in counts.items()) or "no obstacles"
        meshes = [obstacle for obstacle in self.obstacles if obstacle.kind == "mesh"]
        if meshes:
            solids, surfaces = (sum(getattr(mesh, name) for mesh in meshes) for name in ("solid_bodies",
                                                                                          "surface_bodies"))
            pieces = sum(len(mesh.pieces) for mesh in meshes)
            listed += (f" ({counted(solids + surfaces, 'body')}: {solids} solid, {counted(surfaces, 'surface')}; "
                       f"{counted(pieces, 'convex mesh piece')})")
        extent = "x".join(f"{high - low:g}" for low, high in zip(self.low, self.high))
        return (
            f"{self.source}: ok: {self.name}, units {self.units}, bounds {extent}, "
            f"{counted(len(self.obstacles), 'obstacle')}: {listed}"
        )


def _obstacle_document(obstacle) -> dict[str, Any]:
    if obstacle.kind == "box":
        return {"type": "box", "center": obstacle.center.tolist(), "size": obstacle.size.tolist(),
                "rotation": np.asarray(obstacle.rotation).tolist()}
    if obstacle.kind == "sphere":
        return {"type": "sphere", "center": obstacle.center.tolist(), "radius": float(obstacle.radius)}
    if obstacle.kind == "cylinder":
        return {"type": "cylinder", "base": obstacle.base.tolist(), "radius": float(obstacle.radius),
                "height": float(obstacle.height), "rotation": np.asarray(obstacle.rotation).tolist()}
    if obstacle.kind == "convex":
        return {"type": "convex", "vertices": obstacle.vertices.tolist()}
    return {"type": "mesh", "file": obstacle.file, "scale": float(obstacle.scale),
            "translation": np.asarray(obstacle.translation).tolist(),
            "rotation": np.asarray(obstacle.rotation).tolist()}


def _field_name(path):
    name = ""
    for part in path:
        name += f"[{part}]" if isinstance(part, int) else (f".{part}" if name else str(part))
    return name


def _reject_non_finite(node, path, source):
    if isinstance(node, float) and not math.isfinite(node):
        raise SceneError(source, _field_name(path), f"must be a finite number, got {node}")
    if isinstance(node, dict):
        for key, value in node.items():
            _reject_non_finite(value, [*path, key], source)
    elif isinstance(node, list):
        for index, value in enumerate(node):
            _reject_non_finite(value, [*path, index], source)


def _schema_message(error):
    if error.validator == "oneOf" and list(error.path)[:1] == ["robot"]:
        return f"must be down or a unit quaternion [w, x, y, z], got {error.instance!r}"
    if error.validator == "oneOf" and list(error.schema_path)[-2:-1] != ["allOf"]:
        return "a box needs either min and max, or center and size (with an optional rotation)"
    if error.validator == "additionalProperties":
        return error.message.replace("Additional properties are not allowed", "unknown field")
    if error.validator == "enum" and error.path and error.path[-1] == "type":
        return f"unknown obstacle type {error.instance!r}; expected one of box, sphere, cylinder, convex, mesh"
    if error.validator == "required" and isinstance(error.instance, dict):
        missing = next((key for key in error.validator_value if key not in error.instance), None)
        typo = difflib.get_close_matches(missing, [str(key) for key in error.instance], n=1) if missing else []
        if typo:
            return f"{error.message}; {typo[0]!r} is not a field: did you mean {missing!r}?"
    if error.validator == "exclusiveMinimum":
        return f"must be > {error.validator_value}, got {error.instance}"
    if error.validator == "minimum":
        return f"must be >= {error.validator_value}, got {error.instance}"
    if error.validator == "maximum":
        return f"must be <= {error.validator_value:g}, got {error.instance}"
    return error.message


def _validate(data, source):
    if not isinstance(data, dict):
        raise SceneError(source, "", "a scene must be a YAML mapping")
    _reject_non_finite(data, [], source)
    errors = sorted(_VALIDATOR.iter_errors(data), key=lambda e: (len(e.path), list(e.path)))
    if errors:
        # The deepest error on the first offending path is the most specific.
        first_path = list(errors[0].path)
        same_path = [e for e in errors if list(e.path)[: len(first_path)] == first_path]
        error = max(same_path, key=lambda e: len(e.path))
        raise SceneError(source, _field_name(error.path), _schema_message(error))


def _quaternion(raw, source, field_name):
    try:
        return check_unit_quaternion(raw if raw is not None else _IDENTITY)
    except ValueError as error:
        raise SceneError(source, field_name, str(error)) from None


def _build_mesh(spec, base_dir, source, field_name, use_mesh_cache):
    mesh_path = (base_dir / spec["file"]).resolve()
    try:
        mesh = load_mesh_file(mesh_path)
    except OSError as error:
        reason = error.strerror or str(error)
        raise SceneError(source, f"{field_name}.file", f"cannot read mesh {mesh_path}: {reason}") from None
    except ValueError as error:
        raise SceneError(source, f"{field_name}.file", f"cannot read mesh {mesh_path}: {error}") from None
    mesh_file_frame = mesh
    scale = float(spec.get("scale", 1.0))
    quaternion = _quaternion(spec.get("rotation"), source, f"{field_name}.rotation")
    rotation = quaternion_to_matrix(quaternion)
    translation = np.array(spec.get("translation", (0.0, 0.0, 0.0)), dtype=float)
    mesh2scene = np.eye(4)
    mesh2scene[:3, :3] = scale * rotation
    mesh2scene[:3, 3] = translation
    mesh = mesh.copy()
    mesh.apply_transform(mesh2scene)
    try:
        decomposition = convex_pieces(mesh_path, mesh_file_frame, use_cache=use_mesh_cache)
    except ValueError as error:
        raise SceneError(source, f"{field_name}.file", f"mesh {mesh_path}: {error}") from None
    pieces = [ConvexPolytope(vertices @ mesh2scene[:3, :3].T + translation) for vertices in decomposition.pieces]
    # CoACD's pieces of one body leave seams between them (about 1e-4 wide in the shipped meshes), and what
    # runs inside a seam would pass the checks: each such piece grows by a little more, so they overlap.
    seam = MESH_SEAM_CLOSURE * float(np.linalg.norm(mesh.extents))
    pieces = [piece.grown(seam) if seamed else piece for piece, seamed in zip(pieces, decomposition.seamed)]
    for note in decomposition.notes:
        warnings.warn(f"{source}: {field_name}.file: {spec['file']}: {note}", MeshWarning, stacklevel=2)
    return MeshObstacle(file=spec["file"], mesh=mesh, pieces=tuple(pieces), solid_bodies=decomposition.solid_bodies,
                        surface_bodies=decomposition.surface_bodies, scale=scale, translation=translation,
                        rotation=quaternion)


def _build_obstacle(spec, base_dir, source, field_name, use_mesh_cache):
    kind = spec["type"]
    vec = lambda key: np.array(spec[key], dtype=float)  # noqa: E731
    if kind == "box":
        if "min" in spec:
            low, high = vec("min"), vec("max")
            if np.any(high <= low):
                raise SceneError(source, f"{field_name}.max", f"must be > min on every axis, got {spec['max']}")
            return Box(center=0.5 * (low + high), size=high - low)
        rotation = _quaternion(spec.get("rotation"), source, f"{field_name}.rotation")
        return Box(center=vec("center"), size=vec("size"), rotation=rotation)
    if kind == "sphere":
        return Sphere(center=vec("center"), radius=float(spec["radius"]))
    if kind == "cylinder":
        rotation = _quaternion(spec.get("rotation"), source, f"{field_name}.rotation")
        return Cylinder(base=vec("base"), radius=float(spec["radius"]), height=float(spec["height"]), rotation=rotation)
    if kind == "convex":
        try:
            return ConvexPolytope(vec("vertices"))
        except ValueError as error:
            raise SceneError(source, f"{field_name}.vertices", str(error)) from None
    return _build_mesh(spec, base_dir, source, field_name, use_mesh_cache)


def _robot_block(block, units, source):
    """The scene's ``robot`` block with its defaults filled in and its orientation as a matrix."""
    if block is None:
        return None
    if units != "mm":
        raise SceneError(source, "robot", f"the arm models are in mm; this scene is in {units}")
    orientation = block.get("orientation", "down")
    if orientation == "down":
        matrix = _POINTING_DOWN.copy()
    else:
        matrix = quaternion_to_matrix(_quaternion(orientation, source, "robot.orientation"))
    return {
        "model": block["model"],
        "tool": np.array(block.get("tool", (0.0, 0.0, 0.0)), dtype=float),
        "orientation": matrix,
        "tool_radius": float(block.get("tool_radius", 0.0)),
    }


def scene_from_dict(
    data: dict[str, Any],
    source: str | os.PathLike[str] = "<scene>",
    base_dir: str | os.PathLike[str] = ".",
    use_mesh_cache: bool = True,
) -> Scene:
    """Validate a parsed scene document and build its obstacles.

    Parameters
    ----------
    data : dict
        The document, as parsed from YAML.
    source : str
        Name used in error messages.
    base_dir : str or Path
        Folder that relative mesh paths start from.
    use_mesh_cache : bool
        ``False`` recomputes convex decompositions of meshes.

    Returns
    -------
    scene : Scene

    Raises
    ------
    SceneError
    """
    _validate(data, source)
    base_dir = Path(base_dir)
    low = np.array(data["bounds"]["low"], dtype=float)
    high = np.array(data["bounds"]["high"], dtype=float)
    if np.any(high <= low):
        bounds = data["bounds"]
        raise SceneError(
            source, "bounds.high", f"must be > bounds.low on every axis, got low {bounds['low']}, high {bounds['high']}"
        )
    obstacles = tuple(
        _build_obstacle(spec, base_dir, source, f"obstacles[{index}]", use_mesh_cache)
        for index, spec in enumerate(data["obstacles"])
    )
    scene = Scene(
        name=data["name"],
        units=data["units"],
        low=low,
        high=high,
        start=np.array(data["start"], dtype=float),
        goal=np.array(data["goal"], dtype=float),
        obstacles=obstacles,
        energy_overrides=dict(data.get("energy", {})),
        source=str(source),
        description=data.get("description", ""),
        robot=_robot_block(data.get("robot"), data["units"], source),
    )
    for label in ("start", "goal"):
        point = getattr(scene, label)
        if np.any(point < low) or np.any(point > high):
            raise SceneError(source, label, f"{vector_text(point)} is outside the bounds {vector_text(low)} .. "
                                            f"{vector_text(high)}")
        for index, obstacle in enumerate(obstacles):
            if obstacle.contains(point)[0]:
                raise SceneError(source, label, f"{vector_text(point)} is inside obstacles[{index}] ({obstacle.kind})")
    return scene


def load_scene(path: str | os.PathLike[str], use_mesh_cache: bool = True) -> Scene:
    """Read, validate and build a scene file.

    Parameters
    ----------
    path : str or Path
        A YAML scene file.
    use_mesh_cache : bool
        ``False`` recomputes convex decompositions of meshes.

    Returns
    -------
    scene : Scene

    Raises
    ------
    SceneError
        For an unreadable file, malformed YAML or any invalid field.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise SceneError(path, "", f"cannot read the file: {reason}") from None
    try:
        data = yaml.load(text, Loader=_SceneLoader)
    except DuplicateKeyError as error:
        line = error.problem_mark.line + 1
        raise SceneError(path, str(error.key), f"given twice in one mapping (again at line {line})") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(error, "problem", None) or str(error)
        raise SceneError(path, "", f"malformed YAML{where}: {problem}") from None
    return scene_from_dict(data, source=str(path), base_dir=path.parent, use_mesh_cache=use_mesh_cache)
