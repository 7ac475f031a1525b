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

__all__ = ["COORDINATE_LIMIT", "write_text_atomic", "write_bytes_atomic", "write_points_csv", "read_points_csv"]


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


def read_points_csv(path: str | os.PathLike[str]) -> list[tuple[float, ...]]:
    """Read waypoints from a CSV file with header ``x,y,z`` (as ``--out`` writes them).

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
            if not math.isfinite(value):
                raise InputError(path, f"row {number}.{column}", f"must be a finite number, got {cell}")
            if abs(value) > COORDINATE_LIMIT:  # beyond it, squared lengths lose every digit a clearance needs
                raise InputError(path, f"row {number}.{column}", f"must be within +-{COORDINATE_LIMIT:g}, got {cell}")
            values.append(value)
        points.append(tuple(values))
    if len(points) < 2:
        raise InputError(path, "", f"a path needs at least 2 waypoints, got {len(points)}")
    return points
