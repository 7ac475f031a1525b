"""Scenes from the field's formats: OMPL.app problems (``.cfg``) and MoveIt planning scenes (``.scene``).

- **OMPL.app** (``resources/3D/*.cfg``): an INI file whose ``[problem]`` section names the ``world`` mesh
  (COLLADA ``.dae`` or any mesh trimesh reads), ``start.x/y/z``, ``goal.x/y/z`` and ``volume.min.*`` /
  ``volume.max.*`` (optional: without them OMPL.app takes the world's bounding box, grown to hold the start and
  the goal, and so does the importer).  The robot is planned as a point at its reference: the ``robot`` mesh and
  the start's and goal's rotations (``start.theta``, ``start.axis.*``) are ignored.  The scene is in OMPL.app's
  own frame, the one its cfg's start, goal and volume are written in: the world as assimp reads it.  Assimp turns
  a COLLADA file to its Y-up convention, (x, y, z) -> (x, z, -y) for ``Z_UP`` and (x, y, z) -> (-y, x, z) for
  ``X_UP``, and scales it by the file's ``<unit meter>``; the importer reads the up axis and the unit with
  pycollada and gives the mesh that rotation and scale.  It also compares trimesh's reading of the file with
  pycollada's raw one and undoes any turn trimesh made itself (earlier trimesh versions turned Y-up files to
  Z-up; trimesh 4 reads them raw).
- **MoveIt** (the ``.scene`` text format of ``moveit_ros_planning``): every object's boxes, spheres,
  cylinders, cones (as convex polytopes) and meshes (written beside the scene as STL files), posed by the
  object's pose (newer MoveIt) and each shape's own; newer MoveIt's subframes (named poses) are read
  past.  The format has no bounds, start or goal: the caller
  gives the start and goal, and the bounds default to the box of the obstacles, the start and the goal,
  grown by a tenth of its size.
"""

import ast
import configparser
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SceneError
from ..geometry.transforms import matrix_to_quaternion, quaternion_to_matrix

__all__ = ["import_ompl_app", "import_moveit_scene", "YUP_TO_RAW"]

#: The quaternion (w, x, y, z) of -90 degrees about x, (x, y, z) -> (x, z, -y): what assimp does to a ``Z_UP``
#: COLLADA file, and what takes trimesh's Z-up reading of a Y-up file back to the file's raw frame.
YUP_TO_RAW = (math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0)

#: The rotation (w, x, y, z) assimp applies to a COLLADA file of each ``<up_axis>`` to bring it to Y-up (its
#: ``ColladaLoader``): the frame of an OMPL.app cfg's start, goal and volume.
ASSIMP_UP_TURNS = {
    "X_UP": (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)),  # +90 degrees about z: (x, y, z) -> (-y, x, z)
    "Y_UP": (1.0, 0.0, 0.0, 0.0),
    "Z_UP": YUP_TO_RAW,
}


def _float(section, key, source):
    if key not in section:
        raise SceneError(source, f"[problem] {key}", "missing")
    try:
        value = float(section[key])
    except ValueError:
        raise SceneError(source, f"[problem] {key}", f"must be a number, got {section[key]!r}") from None
    if not math.isfinite(value):
        raise SceneError(source, f"[problem] {key}", f"must be finite, got {section[key]!r}")
    return value


def _collada_asset(path):
    """The raw bounds, ``<up_axis>`` and ``<unit meter>`` of a COLLADA file, read by pycollada itself.

    Returns
    -------
    raw_bounds : (2, 3) float
        Of its triangles in the file's raw frame (node transforms applied, the up axis and unit not).
    up_axis : str
        ``X_UP``, ``Y_UP`` or ``Z_UP`` (COLLADA's default, ``Y_UP``, where the file names none).
    unit_meter : float
    """
    import collada  # noqa: PLC0415 - only COLLADA worlds need it

    corners = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)  # pycollada's numpy.matrix
        try:
            document = collada.Collada(str(path), ignore=[collada.common.DaeUnsupportedError,
                                                          collada.common.DaeBrokenRefError])
        except Exception as error:  # pycollada raises many types for bad files
            raise SceneError(path, "", f"not a COLLADA file pycollada reads: {error}") from None
        scene = document.scene
        for geometry in scene.objects("geometry") if scene is not None else ():
            for primitive in geometry.primitives():
                vertices = np.asarray(primitive.vertex, dtype=float).reshape(-1, 3)
                if len(vertices):
                    corners += [vertices.min(axis=0), vertices.max(axis=0)]
    if not corners:
        raise SceneError(path, "", "the COLLADA file places no triangles in its scene")
    corners = np.array(corners)
    asset = document.assetInfo
    up_axis = str(getattr(asset, "upaxis", None) or "Y_UP").strip().upper()
    if up_axis not in ASSIMP_UP_TURNS:
        raise SceneError(path, "asset.up_axis", f"must be X_UP, Y_UP or Z_UP, got {up_axis!r}")
    unit_meter = float(getattr(asset, "unitmeter", None) or 1.0)
    if not (math.isfinite(unit_meter) and unit_meter > 0):
        raise SceneError(path, "asset.unit.meter", f"must be a positive number, got {unit_meter!r}")
    return np.array([corners.min(axis=0), corners.max(axis=0)]), up_axis, unit_meter


def _trimesh_turn(path, read, raw):
    """(3, 3) float: the rotation that takes trimesh's reading of a COLLADA world (its bounds ``read``) to the
    file's raw frame (bounds ``raw``): the identity where trimesh reads it raw, as trimesh 4 does; earlier
    versions turned Y-up files to Z-up."""
    tolerance = 1e-6 * max(float(np.ptp(raw, axis=0).max()), 1e-12)
    if np.allclose(read, raw, atol=tolerance):
        return np.eye(3)
    turned = np.sort(np.stack([read[:, 0], read[:, 2], -read[:, 1]], axis=1), axis=0)  # (x, y, z) -> (x, z, -y)
    if np.allclose(turned, raw, atol=tolerance):
        return quaternion_to_matrix(YUP_TO_RAW)
    raise SceneError(path, "", "trimesh reads this COLLADA file in a frame that is neither the file's raw one nor "
                               "its Y-up turn; cannot place it in the cfg's frame")


def _collada_placement(path, read):
    """How to place trimesh's reading of a COLLADA world (its bounds ``read``) in OMPL.app's frame (assimp's
    reading of it).

    Returns
    -------
    rotation : (3, 3) float
    scale : float
    up_axis : str
    """
    raw, up_axis, unit_meter = _collada_asset(path)
    rotation = quaternion_to_matrix(ASSIMP_UP_TURNS[up_axis]) @ _trimesh_turn(path, read, raw)
    # the turns are permutations with signs: their entries are exactly 0 or +-1, not 1e-16 off (which would
    # leave -1.3e-15 in the bounds inferred from the turned world)
    rotation = np.round(rotation)
    return rotation, unit_meter, up_axis


def import_ompl_app(cfg: str | Path, scene_folder: str | Path) -> dict:
    """A scene document from an OMPL.app problem (see the module text).

    Parameters
    ----------
    cfg : str or Path
    scene_folder : str or Path
        Where the scene will be written: the world's path is made relative to it.

    Returns
    -------
    document : dict
    """
    cfg = Path(cfg)
    parser = configparser.ConfigParser(strict=False, interpolation=None)
    try:
        with open(cfg, encoding="utf-8") as stream:
            parser.read_file(stream)
    except configparser.MissingSectionHeaderError as error:
        raise SceneError(cfg, f"line {error.lineno}", f"not an OMPL.app problem (INI) file: no [section] before "
                                                      f"{error.line.strip()!r}") from None
    except configparser.ParsingError as error:
        number, line = error.errors[0]
        if line[:1] in ("'", '"'):  # configparser keeps the line as its repr
            line = ast.literal_eval(line)
        raise SceneError(cfg, f"line {number}", f"not an INI line ('key = value'): {line.strip()}") from None
    except configparser.Error as error:
        raise SceneError(cfg, "", f"not an OMPL.app problem (INI) file: {error.message.splitlines()[0]}") from None
    except UnicodeDecodeError:
        raise SceneError(cfg, "", "not a text file") from None
    if not parser.has_section("problem"):
        raise SceneError(cfg, "[problem]", "missing: an OMPL.app problem names its world there")
    problem = parser["problem"]
    if "world" not in problem:
        raise SceneError(cfg, "[problem] world", "missing")
    world = (cfg.parent / problem["world"]).resolve()
    if not world.is_file():
        raise SceneError(cfg, "[problem] world", f"cannot read mesh {world}: no such file")
    point = {name: [_float(problem, f"{name}.{axis}", cfg) for axis in "xyz"] for name in ("start", "goal")}
    volume = _volume(problem, cfg)
    from ..geometry.meshes import load_mesh_file  # noqa: PLC0415 - trimesh loads only for the importers

    vertices = load_mesh_file(world).vertices  # read once: its bounds place a COLLADA world and infer a volume
    mesh: dict[str, Any] = {"type": "mesh", "file": _relative(world, Path(scene_folder))}
    rotation, scale, frame = np.eye(3), 1.0, "read as it is"
    if world.suffix.lower() == ".dae":
        read = np.array([vertices.min(axis=0), vertices.max(axis=0)])
        rotation, scale, up_axis = _collada_placement(world, read)
        frame = f"{up_axis} turned to Y-up as assimp reads it" + (f", scaled by {scale:g}" if scale != 1 else "")
        if not np.allclose(rotation, np.eye(3), atol=1e-12):
            mesh["rotation"] = matrix_to_quaternion(rotation)
        if scale != 1:
            mesh["scale"] = scale
    if volume is not None:
        low, high = volume
        bounds_from = "the cfg's volume"
    else:  # as OMPL.app infers them: the world's bounding box, grown to hold the start and the goal
        corners = np.vstack([scale * vertices @ rotation.T, point["start"], point["goal"]])
        low, high = corners.min(axis=0).tolist(), corners.max(axis=0).tolist()
        bounds_from = "the world's bounding box with the start and goal (the cfg has no volume)"
    return {
        "name": _name(problem.get("name", "").strip() or cfg.stem),
        "description": (f"imported from the OMPL.app problem {cfg.name}, in OMPL.app's frame: its world "
                        f"{problem['world']} {frame}; bounds from {bounds_from}; the robot "
                        f"({problem.get('robot', 'none named')}) is planned as a point, its mesh and the start and "
                        f"goal rotations ignored"),
        "units": "m",
        "bounds": {"low": low, "high": high},
        "start": point["start"],
        "goal": point["goal"],
        "obstacles": [mesh],
    }


def _volume(problem, cfg):
    """(low, high) of the cfg's ``volume.min.*`` and ``volume.max.*``, or None where it gives none of the six."""
    volume_keys = [f"volume.{end}.{axis}" for end in ("min", "max") for axis in "xyz"]
    given = [key for key in volume_keys if key in problem]
    if not given:
        return None
    missing = [key for key in volume_keys if key not in problem]
    if missing:
        raise SceneError(cfg, f"[problem] {missing[0]}", f"missing (the cfg gives {given[0]}: a volume needs all "
                                                           "six of volume.min.* and volume.max.*)")
    return ([_float(problem, f"volume.min.{axis}", cfg) for axis in "xyz"],
            [_float(problem, f"volume.max.{axis}", cfg) for axis in "xyz"])


def _relative(path, folder):
    try:
        return str(Path(path).resolve().relative_to(folder.resolve()))
    except ValueError:
        import os  # noqa: PLC0415

        return os.path.relpath(Path(path).resolve(), folder.resolve())


def _name(text):
    cleaned = "".join(character if character.isalnum() or character in "_.-" else "_" for character in text)
    return cleaned or "imported"


class _Lines:
    """The non-empty lines of a text file, with where each came from, for messages."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            text = self.path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise SceneError(self.path, "", "not a text file") from None
        self.lines = [(number, line.strip()) for number, line in enumerate(text.splitlines(), 1) if line.strip()]
        self.index = 0

    def next(self, what):
        if self.index >= len(self.lines):
            raise SceneError(self.path, "", f"ends early: expected {what}")
        number, line = self.lines[self.index]
        self.index += 1
        return number, line

    def close_scene(self):
        """Read the closing ``.`` that ends a MoveIt scene, and nothing after it (prose and cut-off files have
        none; the line at fault is named)."""
        if self.peek() is None:
            number, line = self.lines[-1]
            raise SceneError(self.path, f"line {number}", f"not a MoveIt scene: it ends without the closing '.' "
                                                          f"line (last line {line!r})")
        self.next("the closing '.'")
        if self.peek() is not None:
            number, line = self.lines[self.index]
            raise SceneError(self.path, f"line {number}", f"not a MoveIt scene: text after the closing '.': {line!r}")

    def peek(self):
        return self.lines[self.index][1] if self.index < len(self.lines) else None

    def numbers(self, count, what):
        number, line = self.next(what)
        try:
            values = [float(value) for value in line.split()]
        except ValueError:
            raise SceneError(self.path, f"line {number}", f"{what}: expected {count} numbers, got {line!r}") from None
        if len(values) != count or not all(math.isfinite(value) for value in values):
            raise SceneError(self.path, f"line {number}", f"{what}: expected {count} finite numbers, got {line!r}")
        return values


def _pose(position, quaternion_xyzw):
    """(4, 4) float from a position and a MoveIt quaternion (x, y, z, w)."""

    x, y, z, w = quaternion_xyzw
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm == 0:
        raise ValueError("a zero quaternion")
    pose = np.eye(4)
    pose[:3, :3] = quaternion_to_matrix(np.array([w, x, y, z]) / norm)
    pose[:3, 3] = position
    return pose


def import_moveit_scene(path: str | Path, start, goal, scene_folder: str | Path, bounds=None
                        ) -> tuple[dict, dict[str, "object"]]:
    """A scene document from a MoveIt ``.scene`` file (see the module text).

    Parameters
    ----------
    path : str or Path
    start, goal : (3,) float
    scene_folder : str or Path
        Where the scene will be written (its meshes go beside it).
    bounds : ((3,) float, (3,) float) or None

    Returns
    -------
    document : dict
    meshes : dict
        File name (in ``scene_folder``) -> trimesh.Trimesh to write there.
    """
    import trimesh  # noqa: PLC0415

    lines = _Lines(path)
    _, title = lines.next("the scene's name")
    obstacles: list[dict[str, Any]] = []
    meshes: dict[str, object] = {}
    points = [np.asarray(start, float), np.asarray(goal, float)]
    while lines.peek() is not None and lines.peek() != ".":
        number, line = lines.next("an object")
        if not line.startswith("*"):
            raise SceneError(lines.path, f"line {number}", f"expected an object ('* name'), got {line!r}")
        name = line[1:].strip() or f"object_{len(obstacles)}"
        object_pose = np.eye(4)
        if len(lines.peek().split()) == 3:  # newer MoveIt: the object's own pose, then its shape count
            position = lines.numbers(3, f"{name}: the object's position")
            object_pose = _checked_pose(lines, position, f"{name}: the object's quaternion")
        count = lines.numbers(1, f"{name}: the shape count")[0]
        for shape_number in range(int(count)):
            label = f"{name}, shape {shape_number}"
            type_line, kind = lines.next(f"{label}: a shape type")
            if kind == "mesh":
                vertex_count, triangle_count = (int(value) for value in lines.numbers(2, f"{label}: mesh counts"))
                vertices = np.array([lines.numbers(3, f"{label}: a vertex") for _ in range(vertex_count)])
                triangles = np.array([lines.numbers(3, f"{label}: a triangle") for _ in range(triangle_count)],
                                     dtype=np.int64)
                if triangles.size and (triangles.min() < 0 or triangles.max() >= vertex_count):
                    raise SceneError(lines.path, f"line {type_line}", f"{label}: a triangle names a missing vertex")
            elif kind in ("box", "sphere", "cylinder", "cone"):
                size = lines.numbers({"box": 3, "sphere": 1}.get(kind, 2), f"{label}: {kind} size")
                if not all(value > 0 for value in size):
                    raise SceneError(lines.path, f"line {type_line + 1}", f"{label}: sizes must be > 0, got {size}")
            else:
                raise SceneError(lines.path, f"line {type_line}", f"{label}: unknown shape type {kind!r}; expected "
                                 "box, sphere, cylinder, cone or mesh")
            position = lines.numbers(3, f"{label}: position")
            pose = object_pose @ _checked_pose(lines, position, f"{label}: quaternion")
            lines.numbers(4, f"{label}: colour (r g b a)")
            rotation, centre = pose[:3, :3], pose[:3, 3]
            if kind == "box":
                obstacles.append({"type": "box", "center": centre.tolist(), "size": size,
                                  "rotation": matrix_to_quaternion(rotation)})
                half = 0.5 * np.abs(rotation) @ np.array(size)
                points += [centre - half, centre + half]
            elif kind == "sphere":
                obstacles.append({"type": "sphere", "center": centre.tolist(), "radius": size[0]})
                points += [centre - size[0], centre + size[0]]
            elif kind == "cylinder":  # MoveIt's: centred on its pose, along its z
                radius, length = size
                base = centre - 0.5 * length * rotation[:, 2]
                obstacles.append({"type": "cylinder", "base": base.tolist(), "radius": radius, "height": length,
                                  "rotation": matrix_to_quaternion(rotation)})
                top = centre + 0.5 * length * rotation[:, 2]
                points += [base - radius, base + radius, top - radius, top + radius]  # the end discs' boxes
            elif kind == "cone":  # no cone primitive here: the convex hull of its apex and a 32-gon base
                radius, length = size
                angles = np.linspace(0, 2 * np.pi, 32, endpoint=False)
                local = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.full(32, -length / 2)])
                local = np.vstack([local, [0.0, 0.0, length / 2]])
                corners = local @ rotation.T + centre
                obstacles.append({"type": "convex", "vertices": corners.tolist()})
                points += [corners.min(axis=0), corners.max(axis=0)]
            else:
                file_name = f"{_name(Path(path).stem)}_{_name(name)}_{shape_number}.stl"
                placed = vertices @ rotation.T + centre
                meshes[file_name] = trimesh.Trimesh(placed, triangles, process=False)
                obstacles.append({"type": "mesh", "file": file_name})
                points += [placed.min(axis=0), placed.max(axis=0)]
        next_line = lines.peek()
        if next_line is not None and next_line.isdigit():  # newer MoveIt: the subframes, named poses only
            for subframe in range(int(lines.numbers(1, f"{name}: the subframe count")[0])):
                lines.next(f"{name}: subframe {subframe}'s name")
                lines.numbers(3, f"{name}: subframe {subframe}'s position")
                lines.numbers(4, f"{name}: subframe {subframe}'s quaternion")
    lines.close_scene()
    if bounds is None:
        stacked = np.array(points)
        low, high = stacked.min(axis=0), stacked.max(axis=0)
        margin = 0.1 * max(float(np.max(high - low)), 1e-9)
        bounds = (low - margin, high + margin)
    document = {
        "name": _name(title.split()[0] if title.split() else Path(path).stem),
        "description": f"imported from the MoveIt scene {Path(path).name} ({title})",
        "units": "m",
        "bounds": {"low": [float(value) for value in bounds[0]], "high": [float(value) for value in bounds[1]]},
        "start": [float(value) for value in start],
        "goal": [float(value) for value in goal],
        "obstacles": obstacles,
    }
    return document, meshes


def _checked_pose(lines, position, what):
    number = lines.lines[lines.index][0] if lines.index < len(lines.lines) else None
    quaternion = lines.numbers(4, what)
    try:
        return _pose(position, quaternion)
    except ValueError:
        raise SceneError(lines.path, f"line {number}", f"{what}: a zero quaternion") from None
