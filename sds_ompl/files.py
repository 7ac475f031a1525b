"""Writing result files so that a crash never leaves half a file behind."""

import csv
import io
import math
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from .errors import InputError

#: The largest coordinate a path file may hold, as the scene schema's (scene units).
COORDINATE_LIMIT = 1e9

__all__ = ["COORDINATE_LIMIT", "write_text_atomic", "write_bytes_atomic", "write_points_csv", "read_waypoints"]


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename.

    Raises
    ------
    OSError
        When the folder does not exist or is not writable; ``path`` is then untouched.
    """
    _write_atomic(path, text, "w")


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """:func:`write_text_atomic` for bytes (a mesh file)."""
    _write_atomic(path, data, "wb")


def _write_atomic(path, content, mode):
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        # mkstemp makes the file private (0600); a result file gets the mode any new file gets (0644 under
        # the usual umask 022), so that colleagues can read shared results.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(handle, 0o666 & ~umask)
        with os.fdopen(handle, mode, **({} if "b" in mode else {"newline": ""})) as stream:
            stream.write(content)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_points_csv(path: str | os.PathLike[str], points: Iterable[Iterable[float]]) -> None:
    """Write waypoints ``(m, 3)`` as CSV with header ``x,y,z``, atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["x", "y", "z"])
    writer.writerows([[repr(float(v)) for v in point] for point in points])
    write_text_atomic(path, buffer.getvalue())


def read_waypoints(path: str | os.PathLike[str]) -> list[tuple[float, ...]]:
    """Read waypoints from a CSV file with header ``x,y,z`` (as ``--out`` writes them), or from a path as OMPL
    writes one (OMPL.app's ``.path`` files are of both kinds):

    - the matrix form (``PathGeometric::printAsMatrix``): one state a line, its numbers separated by spaces, of R^3
      (3 numbers a line) or SE(3) (7: x y z and the rotation's quaternion);
    - the printed form (``PathGeometric::print``): ``RealVectorState [x y z]`` a line, or for SE(3) a
      ``Compound state [`` block a state, its ``RealVectorState [x y z]`` then ``SO3State [...]`` and ``]``.

    Of an SE(3) state the position is taken: the robot's reference point, as the OMPL.app importer plans it.

    Returns
    -------
    points : list of (x, y, z) tuples

    Raises
    ------
    InputError
        Naming the file and the row or column at fault.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(path, "", f"cannot read the file: {getattr(error, 'strerror', None) or error}") from None
    first = next((line for line in text.splitlines() if line.strip()), "").strip()
    if first.startswith(OMPL_PRINTED_STARTS):
        return _checked_count(path, _read_ompl_printed(path, text))
    if first and "," not in first and _numbers(first.split()) is not None:
        return _checked_count(path, _read_ompl_matrix(path, text))
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise InputError(path, "", "the file is empty; expected a header x,y,z and at least two rows")
    header = [cell.strip() for cell in rows[0]]
    if header != ["x", "y", "z"]:
        raise InputError(path, "header", f"must be x,y,z, got {','.join(header)}")
    points = []
    for number, row in enumerate(rows[1:], start=2):
        if not row or all(not cell.strip() for cell in row):
            continue
        if len(row) != 3:
            raise InputError(path, f"row {number}", f"needs 3 values, got {len(row)}")
        values = []
        for column, cell in zip("xyz", row):
            try:
                value = float(cell)
            except ValueError:
                raise InputError(path, f"row {number}.{column}", f"not a number: {cell!r}") from None
            _check_coordinate(path, f"row {number}.{column}", value, cell)
            values.append(value)
        points.append(tuple(values))
    return _checked_count(path, points)


def _numbers(cells):
    try:
        return [float(cell) for cell in cells]
    except ValueError:
        return None


def _check_coordinate(path, where, value, cell):
    if not math.isfinite(value):
        raise InputError(path, where, f"must be a finite number, got {cell}")
    if abs(value) > COORDINATE_LIMIT:  # beyond it, squared lengths lose every digit a clearance needs
        raise InputError(path, where, f"must be within +-{COORDINATE_LIMIT:g}, got {cell}")


def _checked_position(path, number, values, cells):
    """(x, y, z): the first three of a state's ``values`` (line ``number``), each checked as a coordinate."""
    for axis, value, cell in zip("xyz", values[:3], cells):
        _check_coordinate(path, f"line {number}.{axis}", value, cell)
    return tuple(values[:3])


#: The numbers a line of OMPL's matrix form holds, by state space: R^3, and SE(3) (position, then quaternion).
OMPL_MATRIX_WIDTHS = {3: "R^3", 7: "SE(3)"}


def _read_ompl_matrix(path, text):
    points = []
    width = None
    for number, line in enumerate(text.splitlines(), start=1):
        cells = line.split()
        if not cells:
            continue
        values = _numbers(cells)
        if values is None:
            raise InputError(path, f"line {number}", f"not a state of numbers separated by spaces: {line.strip()!r}")
        if width is None:
            width = len(values)
            if width not in OMPL_MATRIX_WIDTHS:
                raise InputError(path, f"line {number}", f"a state of {width} numbers; expected 3 (R^3) or 7 (SE(3): "
                                                         "x y z and a quaternion)")
        elif len(values) != width:
            raise InputError(path, f"line {number}", f"a state of {len(values)} numbers, the first line has {width}")
        points.append(_checked_position(path, number, values, cells))
    return points


#: How a path printed by OMPL begins: its header, an R^n state, an SE(3) (compound) state.
OMPL_PRINTED_STARTS = ("Geometric path with", "RealVectorState [", "Compound state [")


def _read_ompl_printed(path, text):
    points = []
    depth = 0  # inside a compound state's brackets
    position_taken = False
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if not line or (number == 1 and line.startswith("Geometric path with")):
            continue
        if line == "Compound state [":
            depth, position_taken = depth + 1, False
        elif line == "]":
            if depth == 0:
                raise InputError(path, f"line {number}", "a ']' closes no compound state")
            if not position_taken:
                raise InputError(path, f"line {number}", "a compound state without a RealVectorState position")
            depth -= 1
        elif line.startswith("RealVectorState [") and line.endswith("]"):
            if depth and position_taken:
                continue  # a compound state's later real vector part (not SE(3)'s layout): the position came first
            cells = line[len("RealVectorState ["):-1].split()
            values = _numbers(cells)
            if values is None or len(values) != 3:
                raise InputError(path, f"line {number}", f"a position of 3 numbers expected, got {line!r}")
            points.append(_checked_position(path, number, values, cells))
            position_taken = True
        elif depth == 0 or not line.endswith("]") or "[" not in line:
            raise InputError(path, f"line {number}", f"not a state as OMPL prints one: {line!r}")
    if depth:
        raise InputError(path, "", "ends inside a compound state (a ']' is missing)")
    return points


def _checked_count(path, points):
    if len(points) < 2:
        raise InputError(path, "", f"a path needs at least 2 waypoints, got {len(points)}")
    return points
