"""One HTML page for a campaign (``sds-ompl report``): settings, tables, plots and each scene's paths in 3-D.

It reads a campaign folder as ``sds-ompl bench`` writes it:

- ``campaign.json`` (planners, runs, time limit, seed, the scenes by name and where their files were) and
  ``environment.json`` (package versions, git revision, Python, CPU, command line): the page's first two tables;
- ``logs/SCENE.log`` (OMPL's benchmark log): each planner's settings as OMPL recorded them;
- ``summary.csv`` and ``runs.csv``: per scene a table (runs, success, time, length, clearance, smoothness,
  energy), the solve-time ECDF and box plots per planner (:mod:`sds_ompl.viz.campaign_plots`);
- ``paths/SCENE/PLANNER/0.csv`` (``--save-paths``): run 0 of each planner in the scene's 3-D viewer
  (:func:`sds_ompl.viz.scene_figure.scene_figure`), which needs the scene file (see :func:`write_report`).

plotly.js is inline once; the 3-D viewers sit in ``<details>`` boxes, the first :data:`OPEN_VIEWERS` open, the
others drawn when opened, so a campaign of many scenes does not hold more WebGL contexts than a browser allows.
"""

import html
import json
import os
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..files import read_waypoints, write_text_atomic
from ..scene.loader import Scene, load_scene
from .campaign_plots import box_figure, exact_runs, time_ecdf_figure
from .html import html_page, plot_div
from .scene_figure import PATH_COLOURS, scene_figure

__all__ = ["OPEN_VIEWERS", "REPORT_FILE", "write_report", "read_campaign", "find_scene_files",
           "recorded_scene_files", "planner_settings", "scene_table"]

#: 3-D viewers open (drawn) when the page opens; the rest draw when their box is opened.
OPEN_VIEWERS = 4
#: The report's file name in a campaign folder (``write_report``'s default).
REPORT_FILE = "report.html"


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
    except OSError as error:
        raise InputError(path, "", f"cannot read the file: {error.strerror or error}") from None
    except ValueError as error:
        raise InputError(path, "", f"not JSON: {error}") from None
    if not isinstance(data, dict):
        raise InputError(path, "", "must hold a JSON object")
    return data


def _read_csv(path: Path, needed: Sequence[str]) -> pd.DataFrame:
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise InputError(path, "", "cannot read the file: No such file or directory") from None
    except (OSError, ValueError) as error:
        raise InputError(path, "", f"cannot read the file as CSV: {error}") from None
    missing = [column for column in needed if column not in frame.columns]
    if missing:
        raise InputError(path, "header", f"missing column(s) {', '.join(missing)}")
    return frame


def read_campaign(results_folder: str | os.PathLike[str]) -> tuple[dict, dict, pd.DataFrame, pd.DataFrame]:
    """Read a campaign folder's records.

    Returns
    -------
    campaign, environment : dict
        ``campaign.json`` and ``environment.json`` (empty when that file is missing).
    runs, summary : pandas.DataFrame
        ``runs.csv`` and ``summary.csv``.

    Raises
    ------
    InputError
        Naming the file (and the field) when the folder, ``campaign.json``, ``runs.csv`` or ``summary.csv`` is
        missing or unreadable.
    """
    folder = Path(results_folder)
    if not folder.is_dir():
        raise InputError(folder, "", "not a folder: give a campaign's results folder (sds-ompl bench --out)")
    if not (folder / "campaign.json").exists():
        raise InputError(folder, "", "not a campaign's results folder: it has no campaign.json (sds-ompl bench --out "
                                     "writes one)")
    campaign = _read_json(folder / "campaign.json")
    for field in ("planners", "scenes"):
        if not isinstance(campaign.get(field), list):
            raise InputError(folder / "campaign.json", field, "missing, or not a list")
    environment = _read_json(folder / "environment.json") if (folder / "environment.json").exists() else {}
    runs = _read_csv(folder / "runs.csv", ["scene", "planner", "run", "exact", "time_s"])
    summary = _read_csv(folder / "summary.csv", ["scene", "planner", "runs", "success_rate"])
    return campaign, environment, runs, summary


def recorded_scene_files(campaign: Mapping[str, Any], results_folder: Path) -> dict[str, list[Path]]:
    """Where ``campaign.json`` says each scene's file is: scene name -> its recorded paths, in order.

    ``sds-ompl bench`` records each file relative to the campaign folder, then absolute
    (:func:`sds_ompl.bench.folder.scene_file_record`); a relative one is taken relative to ``results_folder``
    here, so it holds from any working folder.  Campaigns written before the record have no ``scene_files``:
    an empty dict.
    """
    recorded = campaign.get("scene_files")
    if not isinstance(recorded, Mapping):
        return {}
    paths: dict[str, list[Path]] = {}
    for name, files in recorded.items():
        entries = [files] if isinstance(files, str) else files if isinstance(files, list) else []
        paths[str(name)] = [results_folder / str(entry) for entry in entries if str(entry)]
    return paths


def find_scene_files(names: Sequence[str], campaign: Mapping[str, Any], results_folder: Path,
                     scene_files: Iterable[str | os.PathLike[str]] | Mapping[str, str | os.PathLike[str]] | None,
                     search: Sequence[str | os.PathLike[str]] = ("scenes",)) -> dict[str, Scene]:
    """The campaign's scenes, loaded, by name (a scene whose file is not found is left out).

    ``campaign.json`` names its scenes; their files are, first found: ``scene_files`` (a name -> file mapping,
    or files whose scenes are matched by name), the files ``campaign.json`` records for them
    (:func:`recorded_scene_files`; one that now holds a scene of another name is passed over), an entry of
    ``scenes`` that is itself a file, then ``NAME.yaml`` in the results folder, its ``scenes/`` and the
    ``search`` folders (how campaigns written before the record are still found).
    """
    candidates: dict[str, list[Path]] = {name: [] for name in names}
    loose: list[Path] = []
    if isinstance(scene_files, Mapping):
        for name, file in scene_files.items():
            candidates.setdefault(str(name), []).append(Path(file))
    elif scene_files is not None:
        loose.extend(Path(file) for file in scene_files)
    recorded_list = campaign.get("scene_files")
    if isinstance(recorded_list, list):  # a plain list of files: matched by the names of their scenes
        loose.extend(results_folder / str(file) for file in recorded_list
                     if (results_folder / str(file)).is_file())
    recorded = recorded_scene_files(campaign, results_folder)
    found: dict[str, Scene] = {}
    for file in loose:
        scene = load_scene(file)
        if scene.name in candidates and scene.name not in found:
            found[scene.name] = scene
    for name in names:
        if name in found:
            continue
        for path in recorded.get(name, []):
            if path.is_file():
                scene = load_scene(path)
                if scene.name == name:
                    found[name] = scene
                    break
    for name in names:
        if name in found:
            continue
        folders = [results_folder, results_folder / "scenes", *(Path(place) for place in search)]
        paths = [*candidates[name], Path(name),
                 *(folder / f"{name}{suffix}" for folder in folders for suffix in (".yaml", ".yml"))]
        for path in paths:
            if path.is_file():
                found[name] = load_scene(path)
                break
    return found


def _missing_scene_note(name: str, recorded: Sequence[Path], results_folder: Path, search: Sequence[Path]) -> str:
    """Why scene ``name`` has no file: the recorded file that is gone, or where a file was looked for."""
    shown = list(dict.fromkeys(os.path.abspath(path) for path in recorded))  # to read: the lookup keeps ``..``
    if shown:
        return f"its file {shown[0]} is gone" + (f", and so is {', '.join(shown[1:])}" if len(shown) > 1 else "")
    folders = [results_folder, results_folder / "scenes", *search]
    return f"campaign.json records no file for it, and no {name}.yaml is in {', '.join(map(str, folders))}"


_COMMON = re.compile(r"^(\d+) common properties$")


def planner_settings(log_file: Path) -> dict[str, dict[str, str]]:
    """dict: planner (as OMPL's log names it, ``geometric_sds``) -> its settings (``key = value`` lines) from an
    OMPL benchmark log; empty when the file is missing."""
    try:
        lines = log_file.read_text().splitlines()
    except OSError:
        return {}
    settings: dict[str, dict[str, str]] = {}
    for index, line in enumerate(lines):
        match = _COMMON.match(line.strip())
        if match and index > 0:
            rows = lines[index + 1:index + 1 + int(match.group(1))]
            pairs = [row.split("=", 1) if "=" in row else [row, ""] for row in rows]
            settings[lines[index - 1].strip()] = {key.strip(): value.strip() for key, value in pairs}
    return settings


def _number(value: Any, digits: int = 4) -> str:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return html.escape(str(value))
    if not np.isfinite(number):
        return ""
    return f"{number:.{digits}g}"


def _quartiles(values: pd.Series) -> str:
    values = pd.to_numeric(values, errors="coerce").dropna()
    if values.empty:
        return ""
    q1, median, q3 = (float(values.quantile(q)) for q in (0.25, 0.5, 0.75))
    return f"{median:.4g} <span class=\"muted\">[{q1:.3g}, {q3:.3g}]</span>"


def _table(header: Sequence[str] | None, rows: Iterable[Sequence[str]], css_class: str = "") -> str:
    head = "" if header is None else "<tr>" + "".join(f"<th>{cell}</th>" for cell in header) + "</tr>\n"
    body = "".join("<tr>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>\n" for row in rows)
    attribute = f' class="{css_class}"' if css_class else ""
    return f"<table{attribute}>\n{head}{body}</table>\n"


def scene_table(scene_runs: pd.DataFrame, scene_summary: pd.DataFrame, planners: Sequence[str], units: str) -> str:
    """HTML table: per planner its runs, success, crashes, and median [q1, q3] of time, length, clearance,
    smoothness and energy over the exact runs (``summary.csv``'s rates, ``runs.csv``'s values)."""
    header = ["planner", "runs", "success", "exact and collision-free", "crashes", "time (s)",
              f"length ({units})", f"clearance ({units})", "smoothness (lower is smoother)", "energy"]
    rows = []
    for planner in planners:
        summary = scene_summary[scene_summary["planner"] == planner]
        exact = exact_runs(scene_runs, planner)
        first = summary.iloc[0] if len(summary) else {}
        rows.append([
            html.escape(planner), _number(first.get("runs", int((scene_runs["planner"] == planner).sum()))),
            f"{100 * float(first.get('success_rate', float('nan'))):.0f}%" if len(summary) else "",
            f"{100 * float(first.get('exact_collision_free_rate', float('nan'))):.0f}%"
            if "exact_collision_free_rate" in summary else "",
            _number(first.get("crashes", "")) if len(summary) else "",
            *(_quartiles(exact[column]) if column in exact else "" for column in
              ("time_s", "path_length", "min_clearance", "smoothness", "total_energy")),
        ])
    return _table(header, rows) + ("<p class=\"muted\">Medians over the exact runs, with the first and third quartiles "
                                   "in brackets.</p>")


def _key_values(data: Mapping[str, Any], css_class: str) -> str:
    """A two-column table of ``data`` (a row per key, and per inner key of a nested mapping), wrapped anywhere
    (``key-values``): a command line or a path of any length must not widen the page past its 1400 px."""
    rows: list[list[str]] = []
    for key, value in data.items():
        if isinstance(value, Mapping):  # scene_files' values are lists of paths: shown as a list, not a repr
            rows.extend([f"{html.escape(key)}.{html.escape(str(inner))}",
                         html.escape(", ".join(map(str, item)) if isinstance(item, list) else str(item))]
                        for inner, item in value.items())
        elif isinstance(value, list):
            rows.append([html.escape(key), html.escape(" ".join(map(str, value)) if key == "command_line"
                                                       else ", ".join(map(str, value)))])
        else:
            rows.append([html.escape(key), html.escape(str(value))])
    return _table(None, rows, f"settings key-values {css_class}")


def _settings_table(settings: Mapping[str, Mapping[str, str]]) -> str:
    keys = sorted({key for values in settings.values() for key in values})
    return _table(["setting", *map(html.escape, settings)],
                  ([html.escape(key), *(html.escape(values.get(key, "")) for values in settings.values())]
                   for key in keys), "settings")


def _scene_paths(folder: Path, scene: str, planners: Sequence[str]) -> list[tuple[str, np.ndarray]]:
    paths = []
    for planner in planners:
        file = folder / "paths" / scene / planner / "0.csv"
        if file.is_file():
            paths.append((planner, np.array(read_waypoints(file), dtype=float)))
    return paths


def _anchor(number: int) -> str:
    return f"scene-{number}"


def write_report(results_folder: str | os.PathLike[str], out: str | os.PathLike[str] | None = None,
                 scene_files: Iterable[str | os.PathLike[str]] | Mapping[str, str | os.PathLike[str]] | None = None,
                 search: Sequence[str | os.PathLike[str]] = ("scenes",),
                 warn: Callable[[str], None] | None = None) -> Path:
    """Write a campaign's one-page HTML report (self-contained: plotly.js inline, once).

    Parameters
    ----------
    results_folder : str or PathLike
        A campaign folder (``sds-ompl bench --out``).
    out : str or PathLike or None
        The page; default ``results_folder/report.html``.
    scene_files : iterable of paths, or dict name -> path, or None
        The campaign's scene files, for the 3-D viewers, ahead of those ``campaign.json`` records; without
        them a scene's file is looked for as :func:`find_scene_files` says, and a scene not found gets its
        tables and plots but no viewer.
    search : sequence of str or PathLike
        More folders to look in for ``NAME.yaml`` (default ``scenes`` of the working folder).
    warn : callable or None
        Receives one line per scene whose file was not found, naming the file that is gone (or, for a campaign
        that recorded none, where it was looked for); the page says the same where the viewer would be.

    Returns
    -------
    out : Path

    Raises
    ------
    InputError
        A missing or unreadable record (naming the file and field), a bad scene or path file.
    """
    folder = Path(results_folder)
    campaign, environment, runs, summary = read_campaign(folder)
    out = Path(out) if out is not None else folder / REPORT_FILE
    planners = [str(planner) for planner in campaign["planners"]]
    names = [str(name) for name in campaign["scenes"]]
    names += [name for name in dict.fromkeys(runs["scene"].astype(str)) if name not in names]
    colours = {planner: PATH_COLOURS[index % len(PATH_COLOURS)] for index, planner in enumerate(planners)}
    search_folders = [Path(place) for place in search]
    scenes = find_scene_files(names, campaign, folder, scene_files, search_folders)
    recorded = recorded_scene_files(campaign, folder)
    missing = {name: _missing_scene_note(name, recorded.get(name, []), folder, search_folders)
               for name in names if name not in scenes}
    if warn is not None:
        for name, note in missing.items():
            warn(f"{name}: {note}; the report has no 3-D view of it (give the file with sds-ompl report --scenes)")

    title = f"sds-ompl campaign: {folder.resolve().name}"
    body = [f"<h1>{html.escape(title)}</h1>",
            f"<p class=\"muted\">{len(names)} scene(s), {len(planners)} planner(s), {len(runs)} runs; "
            f"from {html.escape(str(folder))}</p>",
            "<div class=\"header\"><div><h3>Scenes</h3><ul>"
            + "".join(f"<li><a href=\"#{_anchor(number)}\">{html.escape(name)}</a></li>"
                      for number, name in enumerate(names)) + "</ul></div>",
            "<div><h3>Campaign</h3>", _key_values(campaign, "campaign"), "</div>",
            "<div><h3>Environment</h3>",
            _key_values(environment, "environment") if environment else "<p>no environment.json</p>",
            "</div></div>"]
    viewers = 0
    for number, name in enumerate(names):
        scene_runs = runs[runs["scene"].astype(str) == name]
        scene_summary = summary[summary["scene"].astype(str) == name]
        scene = scenes.get(name)
        units = scene.units if scene is not None else "scene units"
        body.append(f"<h2 id=\"{_anchor(number)}\">{html.escape(name)}</h2>")
        if scene is not None and scene.description:
            body.append(f"<p class=\"muted\">{html.escape(scene.description)}</p>")
        body.append(scene_table(scene_runs, scene_summary, planners, units))
        body.append("<div class=\"row\"><div>")
        body.append(plot_div(time_ecdf_figure(scene_runs, planners, colours), f"s{number}-ecdf", "plot-2d"))
        body.append("</div><div>")
        body.append(plot_div(box_figure(scene_runs, planners, colours, units), f"s{number}-box", "plot-2d"))
        body.append("</div></div>")
        if scene is None:
            body.append(f"<p class=\"muted\">No 3-D view: the scene file of {html.escape(name)} was not found "
                        f"({html.escape(missing[name])}; name it with sds-ompl report --scenes FILE ..., or "
                        "write_report's scene_files).</p>")
        else:
            paths = _scene_paths(folder, name, planners)
            figure = scene_figure(scene, paths, title=f"{name}: run 0 of each planner" if paths else name,
                                  colours={label: colours[label] for label, _ in paths})
            note = "" if paths else " (no paths saved: bench --save-paths)"
            body.append(plot_div(figure, f"s{number}-view", "plot-3d", lazy=True, open_=viewers < OPEN_VIEWERS,
                                 summary=f"3-D view: {name}, run 0 of each planner{note}"))
            viewers += 1
        settings = planner_settings(folder / "logs" / f"{name}.log")
        if settings:
            body.append("<details><summary>OMPL's record of the planners' settings</summary>"
                        + _settings_table(settings) + "</details>")
    write_text_atomic(out, html_page(title, "\n".join(body)))
    return out
