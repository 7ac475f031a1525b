"""What the culled sweeps count, and where each count lives in ``CulledNodes.counts`` (the kernels add to it by
these names, not by bare positions)."""

from typing import NamedTuple

__all__ = ["CullCounts", "EVALUATIONS", "FIRST_TIER", "LATER_TIERS", "FULL", "ANCHORS", "EVALUATED_OBSTACLES",
           "COARSE_ANCHORS", "WIDENED"]


class CullCounts(NamedTuple):
    """What the culled sweeps of a search did (``CulledNodes.counts``), every phase together."""

    evaluations: int  # node evaluations
    first_tier: int  # settled on the first tier
    later_tiers: int  # settled once later tiers were added
    full: int  # evaluated on every obstacle
    anchors: int  # anchor scans
    evaluated_obstacles: int  # obstacle evaluations (each: the node and its six candidates)
    coarse_anchors: int  # anchors made from a coarser level's lists (ParentLists), not from every obstacle
    widened: int  # of those, nodes whose move they did not certify, anchored again from every obstacle


#: Each field's index in the counts array (plain ints: numba reads them as compile-time constants).
EVALUATIONS = CullCounts._fields.index("evaluations")
FIRST_TIER = CullCounts._fields.index("first_tier")
LATER_TIERS = CullCounts._fields.index("later_tiers")
FULL = CullCounts._fields.index("full")
ANCHORS = CullCounts._fields.index("anchors")
EVALUATED_OBSTACLES = CullCounts._fields.index("evaluated_obstacles")
COARSE_ANCHORS = CullCounts._fields.index("coarse_anchors")
WIDENED = CullCounts._fields.index("widened")
