"""Interactive plots of a campaign's runs, as Planner Arena draws them: the solve-time ECDF and box plots per planner.

Both take ``runs.csv`` as a DataFrame (the columns of :data:`sds_ompl.bench.records.RUN_COLUMNS`) restricted to
one scene, and give one trace per planner (in ``planners`` order, each in its colour), so that a page's plots and
its 3-D viewer colour a planner alike.
"""

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
import plotly.graph_objects as go  # type: ignore[import-untyped]

__all__ = ["BOX_METRICS", "exact_runs", "time_ecdf_figure", "box_figure"]

#: The box plot's metrics (``runs.csv`` column, axis title; ``{units}`` is the scene's), the first shown first.
BOX_METRICS = (
    ("time_s", "solve time (s)"),
    ("path_length", "path length ({units})"),
    ("min_clearance", "minimum clearance ({units})"),
    ("smoothness", "smoothness (lower is smoother)"),
    ("total_energy", "energy E = L + w_c C"),
)
_LAYOUT = {"template": "plotly_white", "margin": {"l": 60, "r": 10, "t": 40, "b": 50},
           "legend": {"orientation": "h", "y": -0.2}}


def exact_runs(runs: pd.DataFrame, planner: str) -> pd.DataFrame:
    """DataFrame: the runs of ``planner`` with an exact solution."""
    chosen = runs[runs["planner"] == planner]
    return chosen[chosen["exact"].astype(str).str.lower().isin(("true", "1"))]


def _values(frame: pd.DataFrame, column: str) -> list[float]:
    if column not in frame:
        return []
    values = pd.to_numeric(frame[column], errors="coerce").dropna()
    return [float(value) for value in values]


def time_ecdf_figure(runs: pd.DataFrame, planners: Sequence[str], colours: Mapping[str, str], title: str = "") -> Any:
    """The share of each planner's runs solved exactly within a time (log axis), one step line per planner.

    Parameters
    ----------
    runs : pandas.DataFrame
        One scene's rows of ``runs.csv``.
    planners : sequence of str
        The planners, in order (one trace each, empty for a planner without an exact run).
    colours : dict
        Planner -> colour.
    title : str

    Returns
    -------
    figure : plotly.graph_objects.Figure
    """
    figure = go.Figure(layout={**_LAYOUT, "title": {"text": title or "solve time ECDF", "x": 0.02},
                               "xaxis": {"type": "log", "title": {"text": "solve time (s)"}},
                               "yaxis": {"range": [0, 1.02], "title": {"text": "share of runs solved exactly"}}})
    for planner in planners:
        total = int((runs["planner"] == planner).sum())
        times = np.sort(_values(exact_runs(runs, planner), "time_s"))
        shares = np.arange(1, len(times) + 1) / max(total, 1)
        figure.add_trace(go.Scatter(
            x=times, y=shares, mode="lines+markers", line={"shape": "hv", "color": colours[planner]},
            marker={"size": 4}, name=planner,
            hovertemplate=f"{planner}: %{{y:.0%}} solved within %{{x:.3g}} s<extra></extra>"))
    return figure


def box_figure(runs: pd.DataFrame, planners: Sequence[str], colours: Mapping[str, str], units: str,
               title: str = "") -> Any:
    """Box plots of the exact runs per planner, a menu choosing the metric (:data:`BOX_METRICS`).

    Parameters
    ----------
    runs : pandas.DataFrame
        One scene's rows of ``runs.csv``.
    planners : sequence of str
    colours : dict
        Planner -> colour.
    units : str
        The scene's length units, for the axis titles.
    title : str
        Beside the menu (which names the metric); none by default.

    Returns
    -------
    figure : plotly.graph_objects.Figure
        One ``box`` trace per planner; the menu restyles their ``y``.
    """
    metrics = [(column, label.format(units=units)) for column, label in BOX_METRICS]
    exact = {planner: exact_runs(runs, planner) for planner in planners}
    first, first_label = metrics[0]
    layout = {**_LAYOUT, "yaxis": {"type": "log", "title": {"text": first_label}}, "showlegend": False}
    if title:
        layout["title"] = {"text": title, "x": 0.3}
    figure = go.Figure(layout=layout)
    for planner in planners:
        figure.add_trace(go.Box(
            y=_values(exact[planner], first), name=planner, marker={"color": colours[planner], "size": 3},
            boxpoints="all", jitter=0.4, pointpos=0, line={"width": 1.5}))
    buttons = [{"label": label, "method": "update",
                "args": [{"y": [_values(exact[planner], column) for planner in planners]},
                         {"yaxis.type": "log" if column == "time_s" else "linear", "yaxis.title.text": label,
                          "yaxis.autorange": True}]}
               for column, label in metrics]
    figure.update_layout(updatemenus=[{"buttons": buttons, "direction": "down", "x": 0.0, "xanchor": "left",
                                       "y": 1.12, "yanchor": "top", "showactive": True}])
    return figure
