"""Writing result files so that a crash never leaves half a file behind."""

import csv
import io
import os
import tempfile
from pathlib import Path

__all__ = ["write_text_atomic", "write_points_csv"]


def write_text_atomic(path, text):
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename.

    Raises
    ------
    OSError
        When the folder does not exist or is not writable; ``path`` is then untouched.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(handle, "w", newline="") as stream:
            stream.write(text)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_points_csv(path, points):
    """Write waypoints ``(m, 3)`` as CSV with header ``x,y,z``, atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["x", "y", "z"])
    writer.writerows([[repr(float(v)) for v in point] for point in points])
    write_text_atomic(path, buffer.getvalue())
