"""The arm's links as the maker's meshes: convex pieces that hold them, and distances from them.

The shipped model (``maker/link_pieces.npz``, built by :mod:`sds_ompl.robots.make_link_pieces` from the
maker's STL meshes in ``maker/meshes``) gives each of the maker's seven links convex pieces, in the link's own
frame and millimetres, that together hold every point of the link's mesh.  A distance measured from the pieces
is therefore never larger than the distance from the real link: the model errs on the side of collision, by at
most how far the pieces reach outside the mesh (the README's arm section gives the measured figures).

Distances are coal's GJK (and EPA for penetration depth) between a piece and an obstacle, or two pieces; a
piece's bounding sphere gives a lower bound that skips every pair that cannot be the nearest.
"""

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..geometry.coal_shapes import CoalWorld, coal_convex, require_coal
from .make_link_pieces import MAKER_MESH_LINKS

__all__ = ["LinkPieces", "ArmGeometry", "MAKER_MESH_LINKS", "LINK_PIECES_FILE", "tool_piece", "evaluate_near_first"]

#: The shipped collision model (see the module text).
LINK_PIECES_FILE = "maker/link_pieces.npz"


@dataclass(frozen=True)
class LinkPieces:
    """The convex pieces of one link (or of a tool), in its own frame.

    Attributes
    ----------
    name : str
    points : tuple of (h_i, 3) float
        Each piece's hull vertices (mm); empty for a piece that is not a polytope (the tool's capsule).
    shapes : tuple of coal.CollisionGeometry
    piece2link : (p, 4, 4) float
        Where each shape sits in the link's frame (the identity for the mesh pieces).
    centers : (p, 3) float
        Centres of spheres that hold each piece (link frame).
    radii : (p,) float
    bound : LinkPieces or None
        One convex piece that holds all of them (their hull), whose distance bounds theirs from below; None
        when the link is one piece already.
    """

    name: str
    points: tuple
    shapes: tuple
    piece2link: NDArray[np.float64]
    centers: NDArray[np.float64]
    radii: NDArray[np.float64]
    bound: "LinkPieces | None" = None

    @property
    def outline(self) -> "LinkPieces":
        """LinkPieces: :attr:`bound`, or the link itself when it is one piece."""
        return self if self.bound is None else self.bound

    @classmethod
    def from_points(cls, name: str, pieces: list) -> "LinkPieces":
        """LinkPieces: the convex hulls of point sets (k_i, 3), each in the link's frame."""
        points = tuple(np.asarray(piece, dtype=float) for piece in pieces)
        centers = np.array([0.5 * (piece.min(axis=0) + piece.max(axis=0)) for piece in points])
        radii = np.array([np.linalg.norm(piece - center, axis=1).max() for piece, center in zip(points, centers)])
        bound = cls.from_points(name, [np.concatenate(points)]) if len(points) > 1 else None
        return cls(name, points, tuple(coal_convex(piece) for piece in points),
                   np.broadcast_to(np.eye(4), (len(points), 4, 4)).copy(), centers, radii, bound)


def tool_piece(tool: ArrayLike, radius: float) -> LinkPieces:
    """LinkPieces: the tool as one capsule of ``radius`` (mm) from the flange to the tool point (flange frame)."""
    coal = require_coal()
    tip = np.asarray(tool, dtype=float)
    length = float(np.linalg.norm(tip))
    frame = np.eye(4)
    frame[:3, 3] = 0.5 * tip
    if length > 0:  # coal's capsule runs along its own z: turn z onto the tool's direction
        z = tip / length
        helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        x = np.cross(helper, z)
        x /= np.linalg.norm(x)
        frame[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    return LinkPieces("tool", (), (coal.Capsule(float(radius), length),), frame[None], (0.5 * tip)[None],
                      np.array([0.5 * length + float(radius)]))


class _PosedPieces:
    """A link's pieces at one pose: world bounding spheres now, coal transforms on demand (most pieces are
    never asked for: their bounding sphere is farther than the nearest piece found)."""

    def __init__(self, coal, link, link2base):
        self.coal, self.shapes, self.radii = coal, link.shapes, link.radii
        self.piece2base = link2base @ link.piece2link
        self.centers = link.centers @ link2base[:3, :3].T + link2base[:3, 3]
        self._transforms = {}

    def transform(self, index):
        if index not in self._transforms:
            pose = self.piece2base[index]
            self._transforms[index] = self.coal.Transform3s(pose[:3, :3].copy(), pose[:3, 3].copy())
        return self._transforms[index]


def _nearest(coal, posed, shapes, transforms, centers, radii):
    """float: the smallest distance between any posed piece and any of the other shapes (negative: the deepest
    penetration), asking coal only for the pairs whose bounding spheres could be nearer than the nearest found."""
    bounds = np.linalg.norm(posed.centers[:, None, :] - centers[None, :, :], axis=-1) - posed.radii[:, None] - radii
    flat_bounds = bounds.ravel()
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    best, columns = np.inf, bounds.shape[1]
    for flat in np.argsort(flat_bounds).tolist():
        if flat_bounds[flat] >= best:
            break
        i, j = divmod(flat, columns)
        result.clear()
        best = min(best, coal.distance(posed.shapes[i], posed.transform(i), shapes[j], transforms(j), request,
                                       result))
    return best


def evaluate_near_first(bounds: ArrayLike, exact) -> NDArray[np.float64]:
    """Exact values only where they can matter: where the bound allows a collision, and for the minimum.

    Parameters
    ----------
    bounds : (k, m) float
        A lower bound of each value.
    exact : callable ``(row, column) -> float``
        The exact value (never below its bound).

    Returns
    -------
    values : (k, m) float
        Exact where measured; elsewhere the (positive) bound.  Every value <= 0 is exact, and so is the
        smallest value (found nearest-first: once the next bound is no smaller than the smallest exact value
        found, no other entry can be smaller).
    """
    values = np.array(bounds, dtype=float)
    flat_values = values.reshape(-1)
    columns = values.shape[1] if values.ndim == 2 else 1
    best = np.inf
    for flat in np.argsort(flat_values, kind="stable").tolist():
        if flat_values[flat] > 0.0 and flat_values[flat] >= best:
            break
        flat_values[flat] = exact(*divmod(flat, columns))
        best = min(best, flat_values[flat])
    return values


def _distance_matrix(rows: int, columns: int, distance, near_first: bool) -> NDArray[np.float64]:
    """(rows, columns) float of ``distance(row, column, outline)``: every entry exact, or, ``near_first``, the
    outlines' bounds made exact where :func:`evaluate_near_first` needs them."""
    matrix = np.array([[distance(row, column, near_first) for column in range(columns)] for row in range(rows)],
                      dtype=float).reshape(rows, columns)
    if not near_first:
        return matrix
    return evaluate_near_first(matrix, lambda row, column: distance(row, column, False))


class ArmGeometry:
    """Convex pieces of an arm's links, each link posed by its own frame.

    Parameters
    ----------
    links : sequence of LinkPieces
        In the order of the frames given to the distance methods.
    """

    def __init__(self, links) -> None:
        self.links = tuple(links)

    @classmethod
    def shipped(cls) -> "ArmGeometry":
        """ArmGeometry: the maker's seven links, base to flange (read once, then shared)."""
        return _shipped()

    def with_link(self, link: LinkPieces) -> "ArmGeometry":
        """ArmGeometry: these links and one more (a tool), posed by one more frame."""
        return type(self)((*self.links, link))

    # one distance --------------------------------------------------------------------------------------------

    def link_obstacle_distance(self, link2base: ArrayLike, index: int, world: CoalWorld, outline: bool = False
                               ) -> float:
        """float: distance (mm) from link ``index`` posed by ``link2base`` (4, 4) to the nearest obstacle
        (``inf`` without any); with ``outline``, from its :attr:`LinkPieces.outline` (a lower bound, cheaper)."""
        if not len(world.shapes):
            return np.inf
        coal = require_coal()
        link = self.links[index].outline if outline else self.links[index]
        posed = _PosedPieces(coal, link, np.asarray(link2base, dtype=float))
        return _nearest(coal, posed, world.shapes, world.transforms.__getitem__, world.centers, world.radii)

    def link_pair_distance(self, frames: ArrayLike, first: int, second: int, outline: bool = False) -> float:
        """float: distance (mm) between links ``first`` and ``second`` posed by ``frames`` (L, 4, 4)
        (negative: they overlap); with ``outline``, between their outlines (a lower bound, cheaper)."""
        coal = require_coal()
        frames = np.asarray(frames, dtype=float)
        one, other = (self.links[index].outline if outline else self.links[index] for index in (first, second))
        posed, against = _PosedPieces(coal, one, frames[first]), _PosedPieces(coal, other, frames[second])
        return _nearest(coal, posed, against.shapes, against.transform, against.centers, against.radii)

    # many ------------------------------------------------------------------------------------------------------

    def obstacle_distances(self, link2base: ArrayLike, world: CoalWorld, near_first: bool = False
                           ) -> NDArray[np.float64]:
        """Distance (mm) from each link to the nearest obstacle.

        Parameters
        ----------
        link2base : (k, L, 4, 4) float
            Each link's frame for each of k configurations.
        world : sds_ompl.geometry.coal_shapes.CoalWorld
        near_first : bool
            Measure exactly only what :func:`evaluate_near_first` needs (every possible collision and the
            smallest distance); the other entries are the outlines' distances, lower bounds.

        Returns
        -------
        distances : (k, L) float
            Negative: the deepest penetration; ``inf`` without obstacles.
        """
        link2base = np.asarray(link2base, dtype=float)
        if not len(world.shapes):
            return np.full(link2base.shape[:2], np.inf)
        shape = cast(tuple[int, int], link2base.shape[:2])  # of a (k, L, 4, 4) array; numpy types it (int, ...)
        return _distance_matrix(*shape, lambda k, index, outline: self.link_obstacle_distance(
            link2base[k, index], index, world, outline), near_first)

    def nearest_obstacle_distance(self, link2base: ArrayLike, world: CoalWorld) -> NDArray[np.float64]:
        """(k,) float: the smallest of :meth:`obstacle_distances` of each configuration, measured exactly
        only for the links whose outline could be nearest."""
        link2base = np.asarray(link2base, dtype=float)
        return np.array([self.obstacle_distances(frames[None], world, near_first=True).min() for frames in link2base])

    def pair_distances(
        self, link2base: ArrayLike, pairs: Sequence[tuple[int, int]], near_first: bool = False
    ) -> NDArray[np.float64]:
        """Distance (mm) between the links of each pair (negative: they overlap), for k configurations.

        Parameters
        ----------
        link2base : (k, L, 4, 4) float
        pairs : sequence of (int, int)
            Indices into :attr:`links`.
        near_first : bool
            As in :meth:`obstacle_distances`.

        Returns
        -------
        distances : (k, P) float
        """
        link2base = np.asarray(link2base, dtype=float)
        return _distance_matrix(len(link2base), len(pairs), lambda k, column, outline: self.link_pair_distance(
            link2base[k], *pairs[column], outline=outline), near_first)


@lru_cache(maxsize=1)
def _shipped():
    with resources.files(__package__).joinpath(LINK_PIECES_FILE).open("rb") as handle, np.load(handle) as data:
        links = []
        for name in MAKER_MESH_LINKS:
            points, offsets = data[f"{name}/points"], data[f"{name}/offsets"]
            links.append(LinkPieces.from_points(name, [points[a:b] for a, b in zip(offsets[:-1], offsets[1:])]))
    return ArmGeometry(links)
