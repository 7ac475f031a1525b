"""An output folder holds one campaign: refused when it holds another's, resumed or overwritten on request.

``campaign.json`` records what a campaign runs (its configuration, the scenes in order, ``jobs``) and where its
scene files were (``scene_files``, :func:`scene_file_record`: what lets ``sds-ompl report`` find them again
from any working folder); ``environment.json`` records where its numbers came from (package versions, the git
revision, Python, the CPU, the command line, the seed).  A folder that holds either, or any output the harness
writes, belongs to a campaign: ``run_campaign`` refuses it unless asked to resume the same campaign or to
overwrite it.  Overwriting removes exactly what the tool writes there, never other files.
"""

import json
import os
import platform
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

from ..files import write_text_atomic

__all__ = ["CampaignFolderError", "TOOL_OUTPUTS", "prepare_folder", "scene_file_record", "environment_record",
           "write_environment"]

#: Every file or folder the harness and the main job write into a campaign folder.
TOOL_OUTPUTS = (
    "campaign.json", "environment.json", "runs.csv", "summary.csv", "benchmark.db", ".benchmark.db.tmp",
    "logs", "parts", "paths", "plots", "report.html", "paper_tables.md", "paper_tables.csv", "paper_table3.csv",
    "arm_section4.csv", "paper_rv2f_cylinder_sds.prg", "paper_rv2f_cylinder_sds_trajectory.csv",
    *(f"{table}.{suffix}" for table in ("paper_tables_straight_line", "paper_tables_table12", "paper_tables_table3",
                                        "paper_tables_claims", "arm_section4_planners") for suffix in ("csv", "md")),
)


class CampaignFolderError(ValueError):
    """The output folder holds another campaign's results (the message says what to do)."""


def scene_file_record(out_dir, scene_files) -> dict[str, list[str]]:
    """Where a campaign's scene files are, as ``campaign.json`` records them.

    Parameters
    ----------
    out_dir : str or PathLike
        The campaign folder.
    scene_files : mapping of str to str or PathLike
        Scene name -> its file, as the command line gave it (relative to the working folder, or absolute).

    Returns
    -------
    dict
        Scene name -> its file relative to ``out_dir`` (with ``..`` where needed), then absolute.  The relative
        form survives moving the campaign folder together with its scenes (a clone of a repository holding
        both); the absolute one survives moving the campaign folder alone.  Where no relative path exists
        (another drive on Windows) only the absolute one is recorded.
    """
    folder = Path(out_dir).absolute()
    record: dict[str, list[str]] = {}
    for name, file in scene_files.items():
        absolute = Path(os.path.abspath(file))
        try:
            relative = Path(os.path.relpath(absolute, folder)).as_posix()
        except ValueError:
            record[str(name)] = [str(absolute)]
        else:
            record[str(name)] = [relative, str(absolute)]
    return record


def _differences(recorded, wanted):
    """What keeps ``wanted`` from continuing ``recorded``; a campaign may grow by scenes, nothing else.

    Where the scene files are is no difference: a campaign resumed from another working folder, or after its
    folder moved, names the same files by other paths.
    """
    keys = sorted((set(recorded) | set(wanted)) - {"scenes", "scene_files"})
    differences = [f"{key}: {recorded.get(key)!r} there, {wanted.get(key)!r} now" for key in keys
                   if recorded.get(key) != wanted.get(key)]
    missing = [name for name in recorded.get("scenes", []) if name not in wanted.get("scenes", [])]
    if missing:
        differences.append(f"scenes there but not now: {', '.join(missing)}")
    return differences


def _holds_results(out_dir):
    """Whether a campaign folder holds any scene's finished runs (its parts, or the merged tables)."""
    parts = out_dir / "parts"
    return (out_dir / "runs.csv").exists() or (parts.is_dir() and any(parts.glob("*.csv")))


def prepare_folder(out_dir, description: dict, resume: bool = False, overwrite: bool = False) -> None:
    """Make ``out_dir`` this campaign's folder, or raise :class:`CampaignFolderError`.

    Parameters
    ----------
    out_dir : Path
    description : dict
        What the campaign runs (JSON-serialisable); recorded as ``campaign.json``.
    resume : bool
        Continue the campaign recorded there, which must be this one (it may add scenes).
    overwrite : bool
        Remove what the tool wrote there first.
    """
    out_dir = Path(out_dir)
    if resume and overwrite:
        raise CampaignFolderError("--resume and --overwrite exclude each other")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise CampaignFolderError(f"{out_dir} cannot be created: {error.strerror or error}") from None
    present = [name for name in TOOL_OUTPUTS if (out_dir / name).exists()]
    record = out_dir / "campaign.json"
    if present and overwrite:
        for name in present:
            target = out_dir / name
            if target.is_dir():
                shutil.rmtree(target)
            else:
                target.unlink()
    elif present and resume:
        try:
            recorded = json.loads(record.read_text())
        except (OSError, ValueError):
            raise CampaignFolderError(
                f"{out_dir} holds results without a readable campaign.json; use --overwrite to replace them"
            ) from None
        differences = _differences(recorded, description)
        if differences:
            raise CampaignFolderError(
                f"{out_dir} holds another campaign, so --resume cannot continue it ({'; '.join(differences)}); "
                "use --overwrite to replace it, or another --out"
            )
    elif present and not _holds_results(out_dir):
        raise CampaignFolderError(
            f"{out_dir} holds a campaign that was interrupted before any scene finished, so it holds no results "
            f"({', '.join(present[:4])}); use --resume to run that campaign, --overwrite to replace it, or "
            "another --out"
        )
    elif present:
        raise CampaignFolderError(
            f"{out_dir} already holds a campaign's results ({', '.join(present[:4])}"
            f"{', ...' if len(present) > 4 else ''}); use --resume to continue the same campaign, --overwrite to "
            "replace it, or another --out"
        )
    write_text_atomic(record, json.dumps(description, indent=2, sort_keys=True) + "\n")


def _version(package):
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def _git_revision():
    root = Path(__file__).resolve().parents[2]
    try:
        result = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    if result.returncode != 0:
        return None
    return result.stdout.strip() or None


def cpu_model() -> str | None:
    """str or None: the CPU model name of this machine."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def environment_record(seed: int) -> dict:
    """dict: the versions, machine, command line and seed a campaign's numbers came from."""
    packages = {name: _version(name) for name in ("ompl", "python-fcl", "trimesh", "numpy", "numba", "sds_ompl")}
    return {
        "packages": packages,
        "git_revision": _git_revision(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "cpu": cpu_model(),
        "cpu_count": os.cpu_count(),
        "command_line": sys.argv,
        "seed": int(seed),
    }


def write_environment(out_dir, seed: int) -> Path:
    """Write ``environment.json`` into ``out_dir``; returns its path."""
    target = Path(out_dir) / "environment.json"
    write_text_atomic(target, json.dumps(environment_record(seed), indent=2) + "\n")
    return target
