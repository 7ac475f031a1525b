"""Result tables that a benchmark script measures and the documentation includes: CSV and Markdown.

A script builds a :class:`ResultTable` row by row, prints it, and saves it: ``NAME.csv`` (the cells as shown,
every row stamped with when, at which commit, on which machine and by which command it was measured) and
``NAME.md`` (that stamp as one line, then the table), the second rendered from the first by
:func:`render_markdown`, so the documentation's tables can be regenerated from the CSV files and checked.
"""

import csv
import io
import os
import shlex
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

from ..files import write_text_atomic
from .folder import cpu_model

__all__ = [
    "PROVENANCE_COLUMNS", "ResultTable", "add_publish_option", "make_out_folder", "provenance", "render_markdown",
    "save_tables",
]

#: The columns of a result CSV after the table's own: the UTC date, the git commit (``+changes`` when the
#: working tree differed from it), the machine (CPU model and core count) and the command that measured it.
PROVENANCE_COLUMNS = ("measured_on", "commit", "machine", "command")


def _commit() -> str:
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=10", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=False)
        # the tables being published are not changes of the code that measured them
        changes = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no", "--",
                                  ".", ":(exclude)docs/results"], capture_output=True, text=True, timeout=10,
                                 check=False)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + ("+changes" if changes.stdout.strip() else "")


def provenance(command: str | None = None) -> dict[str, str]:
    """dict of str: the :data:`PROVENANCE_COLUMNS` of a table measured now, by ``command`` (default: this one)."""
    if command is None:
        script = Path(sys.argv[0])
        name = f"benchmarks/{script.name}" if script.parent.name == "benchmarks" else script.name
        command = shlex.join(["python", name, *sys.argv[1:]])
    return {
        "measured_on": datetime.now(UTC).strftime("%Y-%m-%d"),
        "commit": _commit(),
        "machine": f"{cpu_model() or 'unknown CPU'}, {os.cpu_count()} cores",
        "command": command,
    }


def _escape(cell: str) -> str:
    return cell.replace("|", "\\|").replace("\n", " ")


class ResultTable:
    """A table of measured results, kept as the strings it is shown with.

    Parameters
    ----------
    name : str
        File stem of the saved table (``NAME.csv``, ``NAME.md``): letters, digits, ``_`` and ``-``.
    columns : sequence of str
        The header.
    """

    def __init__(self, name: str, columns) -> None:
        if not name or not all(character.isalnum() or character in "_-" for character in name):
            raise ValueError(f"a result table's name must be letters, digits, '_' or '-', got {name!r}")
        self.name = name
        self.columns = [str(column) for column in columns]
        clash = set(self.columns) & set(PROVENANCE_COLUMNS)
        if clash:
            raise ValueError(f"columns {sorted(clash)} are the provenance columns' names")
        self.rows: list[list[str]] = []

    def add(self, *cells) -> None:
        """Append a row: one cell per column, each shown as ``str(cell)``."""
        if len(cells) != len(self.columns):
            raise ValueError(f"table {self.name}: a row needs {len(self.columns)} cells, got {len(cells)}")
        self.rows.append([str(cell) for cell in cells])

    def markdown(self) -> str:
        """str: the table in Markdown, without the provenance line."""
        lines = ["| " + " | ".join(_escape(column) for column in self.columns) + " |",
                 "|" + "---|" * len(self.columns)]
        lines += ["| " + " | ".join(_escape(cell) for cell in row) + " |" for row in self.rows]
        return "\n".join(lines) + "\n"

    def print(self) -> None:
        """Print the Markdown table to stdout."""
        print(self.markdown(), end="", flush=True)

    def save(self, folder, command: str | None = None) -> tuple[Path, Path]:
        """Write ``NAME.csv`` and ``NAME.md`` into ``folder`` (made if missing); returns their paths.

        Each file is written through a temporary file and a rename, so a reader never sees half a table.
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        stamp = provenance(command)
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow([*self.columns, *PROVENANCE_COLUMNS])
        for row in self.rows:
            writer.writerow([*row, *(stamp[column] for column in PROVENANCE_COLUMNS)])
        csv_path, markdown_path = folder / f"{self.name}.csv", folder / f"{self.name}.md"
        write_text_atomic(csv_path, buffer.getvalue())
        write_text_atomic(markdown_path, render_markdown(csv_path))
        return csv_path, markdown_path


def render_markdown(csv_path) -> str:
    """The Markdown of a saved result table, from its CSV alone.

    Parameters
    ----------
    csv_path : path
        A CSV written by :meth:`ResultTable.save`.

    Returns
    -------
    markdown : str
        One line saying when, where and by what the table was measured, a blank line, then the table.

    Raises
    ------
    ValueError
        The file lacks the provenance columns, has no rows, or its rows disagree on them.
    """
    with open(csv_path, newline="") as handle:
        header, *rows = list(csv.reader(handle))
    width = len(PROVENANCE_COLUMNS)
    if tuple(header[-width:]) != PROVENANCE_COLUMNS:
        raise ValueError(f"{csv_path}: the last columns must be {', '.join(PROVENANCE_COLUMNS)}")
    if not rows:
        raise ValueError(f"{csv_path}: no rows")
    if any(len(row) != len(header) for row in rows):
        raise ValueError(f"{csv_path}: every row needs {len(header)} cells")
    stamps = {tuple(row[-width:]) for row in rows}
    if len(stamps) != 1:
        raise ValueError(f"{csv_path}: rows measured at different times, commits, machines or by different commands")
    measured, commit, machine, command = stamps.pop()
    table = ResultTable(Path(csv_path).stem, header[:-width])
    for row in rows:
        table.add(*row[:-width])
    return f"*Measured {measured}, commit `{commit}`, {machine}: `{command}`.*\n\n" + table.markdown()


def add_publish_option(parser, folder) -> None:
    """Give a benchmark script's ``argparse`` parser ``--publish``: also save its tables into ``folder``."""
    parser.add_argument("--publish", action="store_const", const=Path(folder), default=None,
                        help=f"also write the tables (Markdown and CSV) into {Path(folder).name}/ of the "
                             "documentation, which includes them")


def make_out_folder(parser, folder) -> Path:
    """Make a benchmark script's ``--out`` folder before it measures (so that a folder that cannot be made costs no
    benchmark); a folder that cannot be made is the parser's one-line error.  Returns the folder."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        parser.error(f"--out {folder}: cannot make the folder ({error.strerror})")
    return folder


def save_tables(tables, out, publish=None) -> None:
    """Save every :class:`ResultTable` of ``tables`` into ``out``, and into ``publish`` unless it is None."""
    for folder in (out, publish):
        if folder is not None:
            for table in tables:
                table.save(folder)
