"""One place for every numerical tolerance the package uses.

Scattered literals such as ``1e-9`` hide which comparisons are meant to be
exact and which absorb solver noise; naming them here makes that visible.
"""

from dataclasses import dataclass

__all__ = ["Tolerances", "TOL"]


@dataclass(frozen=True)
class Tolerances:
    """Numerical tolerances, in scene length units unless stated otherwise.

    :data:`TOL` is the one instance the package reads, and it is frozen: the
    compiled kernels take these values when they are called, and the scene
    loader and the tests rely on them, so they are documentation of the
    package's contracts, not settings.  The convergence tolerance of the
    search, which is a setting, is ``SearchOptions.tolerance``.

    Attributes
    ----------
    quaternion_norm : float
        Largest accepted deviation of a rotation quaternion's norm from 1
        (dimensionless); a quaternion further off is rejected, not normalised,
        because it is more likely a typo than rounding.
    coplanar : float
        Two hull facets whose (normal, offset) differ by less than this are
        the same plane of a convex polytope.
    containment : float
        For scene checks (a start or goal inside an obstacle): a point counts
        as inside only when it is deeper than this below the surface.
    contact : float
        For collision checks: a point or segment closer than this to an
        obstacle's surface collides.  Touching is contact, as in FCL, so a
        path reported collision-free keeps a positive distance.
    analytic_distance : float
        Agreement expected between closed-form distances.
    fcl_distance : float
        Agreement expected where FCL's iterative (GJK/EPA) solver is used
        (python-fcl's cylinder distances are off by up to 7e-4).
    shortest_capsule : float
        A segment shorter than this is given to FCL as a point: FCL's GJK
        misjudges near-degenerate capsules (a 1e-9 long one 1.83 from a box
        reads 2.31).
    parallel : float
        Two unit vectors whose cross product is shorter than this are
        treated as parallel (dimensionless).
    """

    quaternion_norm: float = 1e-6
    coplanar: float = 1e-7
    containment: float = 1e-9
    contact: float = 1e-9
    analytic_distance: float = 1e-6
    fcl_distance: float = 1e-3
    shortest_capsule: float = 1e-6
    parallel: float = 1e-12


TOL = Tolerances()
