"""Pictures in the browser: the 3-D scene viewer, the arm following a path, and the campaign report.

Every page is one self-contained HTML file (plotly.js inline): :func:`view_scene` (``sds-ompl view``) and
:func:`write_report` (``sds-ompl report``); the figures are :func:`scene_figure`, :func:`add_arm_animation`,
:func:`time_ecdf_figure` and :func:`box_figure`.
"""

from .arm_animation import add_arm_animation
from .campaign_plots import box_figure, time_ecdf_figure
from .html import html_page, plot_div, read_paths, view_scene, write_figure_html
from .report import write_report
from .scene_figure import scene_figure, trace_count

__all__ = ["scene_figure", "trace_count", "add_arm_animation", "time_ecdf_figure", "box_figure", "view_scene",
           "write_figure_html", "html_page", "plot_div", "read_paths", "write_report"]
