"""Self-contained HTML pages of Plotly figures, and the scene viewer (``sds-ompl view``).

A page carries plotly.js inline, once, however many figures it holds: it opens with no network.  Each figure
is a ``<div>`` with its JSON beside it in a ``<script type="application/json">``; a small script draws it with
``Plotly.newPlot`` (then adds its animation frames) once the page is laid out, or only while a ``<details>``
around it is open (:func:`plot_div`'s ``lazy``; closing it frees its WebGL context, of which a browser keeps
about 16).  3-D scenes render at the screen's pixel ratio, not Plotly's default of 2 (four times the pixels on
a standard screen).  When a figure is drawn its div gets ``data-state="ready"`` and ``window.sdsViz.ready``
counts it (``window.sdsViz.times`` has when each step ended, ms), so a test, or a user's script, can tell a
page has finished drawing.  Pages are written through a temporary file and a rename.
"""

import html
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import plotly.io as pio  # type: ignore[import-untyped]
import plotly.offline  # type: ignore[import-untyped]

from ..errors import InputError
from ..files import read_waypoints, write_text_atomic
from ..robots import check_scene_path
from ..scene.loader import load_scene
from .arm_animation import MAX_FRAMES, add_arm_animation
from .scene_figure import scene_figure

__all__ = ["PLOT_CONFIG", "figure_json", "plot_div", "html_page", "write_figure_html", "read_paths", "path_labels",
           "view_scene"]

#: Plotly's config for every figure: resizes with the page, no logo, no link to Plotly's servers.
PLOT_CONFIG = {"responsive": True, "displaylogo": False, "showLink": False, "showSendToCloud": False}

_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto; padding: 0 16px;
       max-width: 1400px; color: #222; }
h1 { font-size: 1.5em; margin: 0.6em 0 0.2em; } h2 { font-size: 1.25em; margin-top: 1.6em; }
h3 { font-size: 1.05em; } .muted { color: #666; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.85em; }
th, td { border: 1px solid #d0d4da; padding: 2px 7px; text-align: right; vertical-align: top; }
table.settings td { text-align: left; } table.settings td:first-child { white-space: nowrap; }
table.key-values { table-layout: fixed; width: 100%; max-width: 100%; }
table.key-values td { overflow-wrap: anywhere; word-break: break-word; }
table.key-values td:first-child { width: 11em; white-space: normal; }
th { background: #f0f2f5; } td:first-child, th:first-child { text-align: left; }
.plot { width: 100%; } .viewer { height: calc(100vh - 16px); } .plot-3d { height: 640px; } .plot-2d { height: 380px; }
.row { display: flex; flex-wrap: wrap; gap: 8px; } .row > div { flex: 1 1 420px; min-width: 0; }
.header { display: grid; grid-template-columns: fit-content(22%) minmax(0, 1fr) minmax(0, 1.4fr); gap: 32px; }
.header li { overflow-wrap: anywhere; }
.header h3 { margin: 0.4em 0 0.2em; }
details > summary { cursor: pointer; font-weight: 600; margin: 0.5em 0; }
"""

_SCRIPT = """
window.sdsViz = {ready: 0, drawn: {}, times: {plotly: performance.now()}};
function sdsDraw(id) {
  var div = document.getElementById(id);
  if (!div || div.dataset.state) { return; }
  div.dataset.state = "drawing";
  var times = window.sdsViz.times[id] = {start: performance.now()};
  var figure = JSON.parse(document.getElementById(id + "-figure").textContent);
  times.parsed = performance.now();
  // 3-D scenes render at the screen's own pixel ratio (Plotly's default is 2, four times the pixels on a
  // standard screen, which a software renderer feels on a large scene)
  var config = Object.assign({plotGlPixelRatio: Math.max(1, Math.min(2, window.devicePixelRatio || 1))},
                             figure.config || {});
  Plotly.newPlot(div, figure.data, figure.layout || {}, config).then(function () {
    times.plotted = performance.now();
    return figure.frames ? Plotly.addFrames(div, figure.frames) : null;
  }).then(function () {
    div.dataset.state = "ready";
    window.sdsViz.ready += 1;
    window.sdsViz.drawn[id] = times.ready = performance.now();
  });
}
function sdsErase(id) {
  var div = document.getElementById(id);
  if (div && div.dataset.state === "ready") {
    Plotly.purge(div);
    delete div.dataset.state;
    window.sdsViz.ready -= 1;
  }
}
document.addEventListener("DOMContentLoaded", function () {
  // drawn once the whole page is laid out, so that each figure takes its box's final width
  document.querySelectorAll("div.plot[data-eager]").forEach(function (div) { sdsDraw(div.id); });
  document.querySelectorAll("details[data-plot]").forEach(function (box) {
    box.addEventListener("toggle", function () { (box.open ? sdsDraw : sdsErase)(box.dataset.plot); });
    if (box.open) { sdsDraw(box.dataset.plot); }
  });
});
"""


def figure_json(figure: Any) -> str:
    """str: the figure (data, layout, frames) and :data:`PLOT_CONFIG` as JSON that is safe inside a ``<script>``.

    Numpy arrays are written as typed binary (base64) by Plotly, which also escapes ``<``, ``>`` and ``/`` in
    every string, so that no title or label can close the script element.
    """
    text = pio.to_json(figure, validate=False, pretty=False)
    if not text.endswith("}"):
        raise ValueError("plotly wrote a figure that is not a JSON object")
    return text[:-1] + ',"config":' + json.dumps(PLOT_CONFIG) + "}"


def plot_div(figure: Any, div_id: str, css_class: str = "plot-3d", lazy: bool = False, summary: str = "",
             open_: bool = True) -> str:
    """HTML for one figure: its div, its JSON, and what draws it.

    Parameters
    ----------
    figure : plotly.graph_objects.Figure
    div_id : str
        Unique in the page (letters, digits, ``-``, ``_``).
    css_class : str
        The div's class (its height): ``plot-3d``, ``plot-2d`` or ``viewer``.
    lazy : bool
        Draw only while a ``<details>`` (titled ``summary``) around it is open; ``open_`` opens it at first.
    summary : str
    open_ : bool

    Returns
    -------
    html : str
    """
    if not div_id.replace("-", "").replace("_", "").isalnum():
        raise ValueError(f"div_id must be letters, digits, - and _, got {div_id!r}")
    eager = "" if lazy else " data-eager"
    piece = (f'<div id="{div_id}" class="plot {css_class}"{eager}></div>\n'
             f'<script type="application/json" id="{div_id}-figure">{figure_json(figure)}</script>\n')
    if not lazy:
        return piece
    return (f'<details data-plot="{div_id}"{" open" if open_ else ""}><summary>{html.escape(summary)}</summary>\n'
            f"{piece}</details>\n")


def html_page(title: str, body: str) -> str:
    """str: a whole HTML page around ``body`` with plotly.js inline (once) and the drawing script."""
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        f"<title>{html.escape(title)}</title>\n"
        f"<style>{_STYLE}</style>\n<script type=\"text/javascript\">{plotly.offline.get_plotlyjs()}</script>\n"
        f"<script>{_SCRIPT}</script>\n</head>\n<body>\n{body}\n</body>\n</html>\n"
    )


def write_figure_html(figure: Any, out: str | os.PathLike[str], title: str | None = None) -> Path:
    """Write one figure filling the window as a self-contained page (atomically); returns the path."""
    out = Path(out)
    name = title or str(figure.layout.title.text or out.stem)
    write_text_atomic(out, html_page(name, plot_div(figure, "viewer", css_class="viewer")))
    return out


def path_labels(path_files: Sequence[str | os.PathLike[str]]) -> list[str]:
    """list of str: each file's stem, or ``folder/stem`` where stems repeat (``paths/SCENE/PLANNER/0.csv``)."""
    paths = [Path(path) for path in path_files]
    stems = [path.stem for path in paths]
    return [f"{path.parent.name}/{path.stem}" if stems.count(path.stem) > 1 else path.stem for path in paths]


def read_paths(path_files: Sequence[str | os.PathLike[str]]) -> list[tuple[str, np.ndarray]]:
    """Read path CSV files (header ``x,y,z``), each labelled by :func:`path_labels`.

    Returns
    -------
    paths : list of (label, (m, 3) float)

    Raises
    ------
    InputError
        Naming the file and the field (a missing file, a header other than ``x,y,z``, a bad number).
    """
    return [(label, np.array(read_waypoints(path), dtype=float))
            for label, path in zip(path_labels(path_files), path_files)]


def view_scene(scene_path: str | os.PathLike[str], path_files: Sequence[str | os.PathLike[str]] = (),
               arm: bool = False, out: str | os.PathLike[str] = "view.html", frames: int = MAX_FRAMES) -> Path:
    """Write the 3-D viewer of a scene and its paths (``sds-ompl view``).

    Parameters
    ----------
    scene_path : str or PathLike
        A scene file.
    path_files : sequence of str or PathLike
        Path CSV files (``x,y,z``, the scene's units), labelled by their stems.
    arm : bool
        Add the scene's robot following the first path (an animation with a slider and a play button).
    out : str or PathLike
        The HTML file to write (its folder must exist).
    frames : int
        Most animation frames.

    Returns
    -------
    out : Path

    Raises
    ------
    InputError
        A missing or invalid scene or path file (naming the file and field), ``arm`` without a path, or
        ``arm`` on a scene without a ``robot`` block.
    """
    scene = load_scene(scene_path)
    paths = read_paths(path_files)
    figure = scene_figure(scene, paths)
    if arm:
        if not paths:
            raise InputError(scene_path, "", "the arm follows the first path: give a path file")
        if scene.robot is None:
            raise InputError(scene_path, "robot", "the scene has no robot block, so there is no arm to show")
        label, points = paths[0]
        try:
            add_arm_animation(figure, scene, check_scene_path(scene, points), label=label, frames=frames)
        except ValueError as error:
            raise InputError(path_files[0], "", str(error)) from None
    return write_figure_html(figure, out, title=f"{scene.name}: sds-ompl view")
