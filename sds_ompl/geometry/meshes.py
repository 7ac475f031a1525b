"""Mesh obstacles: loading through trimesh and cached convex decomposition.

The energy model (eqs. 1-5) and the exact checks need convex pieces.  A mesh
file is first split into its connected bodies (a triangle soup of 300 boxes is
300 bodies), and each body becomes pieces by what it is:

- a closed convex body is one piece, its hull;
- a closed non-convex body is split into convex pieces by CoACD;
- an open surface (a wall of two triangles, a shell) stays a surface: each of
  its planar convex patches (coplanar neighbouring triangles whose union is
  convex; else each triangle) becomes a thin slab, ``SURFACE_THICKNESS`` of
  the mesh's diagonal thick, centred on the patch, so that a segment crossing
  the surface collides and the energy sees a wall.

CoACD takes seconds a body, so the decomposition is cached, keyed by the mesh
file's bytes and the decomposition settings.  They are looked up first beside the mesh
(``arch.stl.convex.npz``, which lets a repository ship them, see
:func:`write_cache_beside`), then in the user cache (``$SDS_OMPL_CACHE`` or
``~/.cache/sds_ompl``), which is where new decompositions are written, so that
loading a scene never adds files to the user's mesh folders.
"""

import contextlib
import hashlib
import json
import os
import warnings
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "MESH_SEAM_CLOSURE",
    "DECOMPOSITION_THRESHOLD",
    "SURFACE_THICKNESS",
    "MeshDecomposition",
    "load_mesh_file",
    "user_cache_dir",
    "decompose_mesh",
    "convex_pieces",
    "write_cache_beside",
]

#: CoACD concavity threshold; lower gives more, tighter pieces.
DECOMPOSITION_THRESHOLD = 0.05
_DECOMPOSITION_SEED = 0
_CACHE_FORMAT = 2
#: Thickness of the slab that stands for an open surface's patch, as a share of the mesh's diagonal.
SURFACE_THICKNESS = 1e-4
#: Bodies whose vertices pair off within this share of their size are copies of one shape (decomposed once).
_SAME_SHAPE = 1e-4
#: Bodies listed by number in one note, at most.
_NOTES_LISTED = 5
#: An open body with at most this share of its edges on its boundary looks like a solid with holes.
_NEARLY_CLOSED = 0.05


#: How far each convex piece of a mesh is grown, as a share of the mesh's diagonal, so that neighbouring
#: pieces overlap: CoACD leaves seams between them (about 1e-4 wide, 1e-5 of the diagonal, in the shipped
#: meshes) and some outer faces that stop as far short of the mesh's surface.
MESH_SEAM_CLOSURE = 1e-4


def load_mesh_file(path: str | os.PathLike[str]) -> "trimesh.Trimesh":
    """Load a triangle mesh (STL, OBJ, PLY, GLB, ...) through trimesh.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    mesh : trimesh.Trimesh
        A scene file with several geometries is concatenated into one mesh.

    Raises
    ------
    OSError
        When the file is missing or unreadable.
    ValueError
        When trimesh cannot read a mesh with faces from it.
    """
    import trimesh  # noqa: PLC0415 - trimesh loads only for scenes with meshes

    path = Path(path)
    with open(path, "rb") as stream:  # raises a clear OSError for missing files
        stream.read(1)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PendingDeprecationWarning)  # pycollada's numpy.matrix, for .dae
            mesh = trimesh.load(str(path), force="mesh", process=True)
    except Exception as error:  # trimesh raises many types for bad files
        raise ValueError(f"trimesh cannot read it ({error})") from error
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError("the file holds no triangles")
    return mesh


def user_cache_dir() -> Path:
    """Path: the per-user cache folder for decompositions."""
    configured = os.environ.get("SDS_OMPL_CACHE")
    if configured:
        return Path(configured)
    return Path.home() / ".cache" / "sds_ompl"


def _beside(path):
    return path.with_name(path.name + ".convex.npz")


def _cache_key(path):
    digest = hashlib.sha256(Path(path).read_bytes())
    digest.update(f"coacd:{DECOMPOSITION_THRESHOLD}:{_DECOMPOSITION_SEED}:{SURFACE_THICKNESS}:{_CACHE_FORMAT}".encode())
    return digest.hexdigest()


@dataclass
class MeshDecomposition:
    """What a mesh file became, in the file's own frame.

    Attributes
    ----------
    pieces : list of (m_i, 3) float
        Vertices of each convex piece.
    seamed : (p,) bool
        Whether each piece is one of several CoACD pieces of one body (they leave seams between them, which the
        loader closes by growing them by ``MESH_SEAM_CLOSURE``).
    solid_bodies, surface_bodies : int
        How many connected bodies are closed (solid) and open (surfaces).
    notes : list of str
        What was assumed about bodies that are neither a clean solid nor a clean surface.
    """

    pieces: list
    seamed: NDArray[np.bool_]
    solid_bodies: int
    surface_bodies: int
    notes: list = field(default_factory=list)


def _read_cache(cache_file, key):
    try:
        with open(cache_file, "rb") as handle, np.load(handle, allow_pickle=False) as data:  # closed if damaged
            if str(data["key"]) != key:
                return None
            counts, stacked = data["counts"], data["vertices"]
            seamed, bodies, notes = data["seamed"], data["bodies"], json.loads(str(data["notes"]))
    except (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile):  # a damaged cache is recomputed
        return None
    return MeshDecomposition(np.split(stacked, np.cumsum(counts)[:-1]), seamed.astype(bool), int(bodies[0]),
                             int(bodies[1]), notes)


def _write_cache(cache_file, key, decomposition):
    cache_file.parent.mkdir(parents=True, exist_ok=True)
    temporary = cache_file.with_name(cache_file.name + f".{os.getpid()}.tmp.npz")
    np.savez(
        temporary,
        key=np.array(key),
        counts=np.array([len(piece) for piece in decomposition.pieces]),
        vertices=np.concatenate(decomposition.pieces),
        seamed=np.asarray(decomposition.seamed, dtype=bool),
        bodies=np.array([decomposition.solid_bodies, decomposition.surface_bodies]),
        notes=np.array(json.dumps(decomposition.notes)),
    )
    os.replace(temporary, cache_file)  # atomic: a reader never sees half a file


def _coacd_pieces(body):
    import coacd  # noqa: PLC0415 - CoACD loads only when a closed non-convex body is not in the cache

    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(np.asarray(body.vertices), np.asarray(body.faces)),
        threshold=DECOMPOSITION_THRESHOLD,
        seed=_DECOMPOSITION_SEED,
    )
    return [np.asarray(vertices, dtype=float) for vertices, _ in parts]


def _coacd_by_shape(body, shapes):
    """CoACD's pieces of a closed body, decomposed once per shape: a world that places copies of one shape
    by translation (a forest of the same trees) decomposes it once.  Two bodies are one shape when their
    vertices, relative to their bounding boxes' corners, pair off within ``_SAME_SHAPE`` of the size (an STL
    keeps float32: copies differ in the 7th digit) and the paired triangles are the same."""
    from scipy.spatial import cKDTree  # noqa: PLC0415

    vertices, faces = np.asarray(body.vertices, dtype=float), np.asarray(body.faces)
    corner = vertices.min(axis=0)
    size = float(np.ptp(vertices, axis=0).max()) or 1.0
    relative = (vertices - corner) / size
    triangles = {tuple(face) for face in np.sort(faces, axis=1).tolist()}
    candidates = shapes.setdefault((len(vertices), len(faces)), [])
    for other_relative, other_triangles, other_size, other_corner, found in candidates:
        if abs(other_size - size) > _SAME_SHAPE * size:
            continue
        distance, pairs = cKDTree(other_relative).query(relative)
        if distance.max() > _SAME_SHAPE or len(np.unique(pairs)) != len(pairs):
            continue
        if {tuple(face) for face in np.sort(pairs[faces], axis=1).tolist()} == other_triangles:
            return [piece + (corner - other_corner) for piece in found]
    found = _coacd_pieces(body)
    candidates.append((relative, triangles, size, corner, found))
    return found


def _surface_slabs(body, thickness):
    """Vertices (2m, 3) of the slab of each planar convex patch of an open body: the patch moved half the
    thickness out along its normal and half in."""
    from scipy.spatial import ConvexHull  # noqa: PLC0415

    facet_of = np.full(len(body.faces), -1)
    patches = []
    for facet in body.facets:  # coplanar neighbouring triangles; a convex union is one patch
        corners = body.vertices[np.unique(body.faces[facet])]
        normal = body.face_normals[facet[0]]
        in_plane = corners - corners.mean(axis=0)
        basis = np.linalg.svd(in_plane)[2][:2]
        hull_area = ConvexHull(in_plane @ basis.T).volume  # a 2-D hull's "volume" is its area
        if abs(hull_area - body.area_faces[facet].sum()) <= 1e-9 * max(hull_area, 1e-300):
            facet_of[facet] = len(patches)
            patches.append((corners, normal))
    for face in np.flatnonzero(facet_of < 0):
        patches.append((body.vertices[body.faces[face]], body.face_normals[face]))
    half = 0.5 * thickness
    return [np.concatenate([corners + half * normal, corners - half * normal]) for corners, normal in patches]


def decompose_mesh(mesh: "trimesh.Trimesh") -> MeshDecomposition:
    """MeshDecomposition: a mesh split into bodies, each body into convex pieces by what it is (module text)."""
    mesh = _without_degenerate_triangles(mesh)
    if not len(mesh.faces):
        raise ValueError("every triangle of the file has no area")
    bodies = _bodies(mesh)
    thickness = SURFACE_THICKNESS * float(np.linalg.norm(mesh.extents))
    pieces: list[NDArray[np.float64]] = []
    seamed: list[bool] = []
    solids = surfaces = 0
    # a body's shape -> CoACD's pieces of it (see _coacd_by_shape)
    shapes: dict[tuple[int, int], list[tuple[NDArray[np.float64], set[tuple[int, ...]], float, NDArray[np.float64],
                                             list[NDArray[np.float64]]]]] = {}
    unwound, holed, flat = [], [], []  # bodies taken on an assumption, for the notes
    for number, body in enumerate(bodies):
        closed = body.is_watertight
        if closed and _flat(body):  # a closed surface with no inside: a double-sided wall
            flat.append(number)
            closed = False
        if closed:
            solids += 1
            if not body.is_winding_consistent:
                unwound.append(number)
            elif body.volume < 0:  # wound inside out: the same solid, the right way round for CoACD
                body.invert()
            convex = body.is_convex or _surface_on_hull(body)  # trimesh's test needs the winding right
            found = [np.asarray(body.vertices, dtype=float)] if convex else _coacd_by_shape(body, shapes)
            pieces.extend(found)
            seamed.extend([len(found) > 1] * len(found))
            continue
        surfaces += 1
        boundary = _boundary_edge_share(body)
        if 0 < boundary <= _NEARLY_CLOSED:
            holed.append((number, len(body.faces), boundary))
        found = _surface_slabs(body, thickness)
        pieces.extend(found)
        seamed.extend([False] * len(found))
    notes = []
    if flat:
        notes.append(f"{_bodies_named(flat)} closed but flat (no volume): taken as a surface")
    if unwound:
        notes.append(f"{_bodies_named(unwound)} closed but wound inconsistently: taken as solid")
    for number, triangles, boundary in holed[:_NOTES_LISTED]:
        notes.append(f"body {number} ({triangles} triangles) is open, with {100 * boundary:.1f} % of its edges on "
                     f"holes: taken as a surface (its inside is free space)")
    if len(holed) > _NOTES_LISTED:
        notes.append(f"{len(holed) - _NOTES_LISTED} more bodies are open with few holes: taken as surfaces")
    return MeshDecomposition(pieces, np.array(seamed, dtype=bool), solids, surfaces, notes)


def _bodies(mesh):
    """list of trimesh.Trimesh: the mesh's connected bodies (triangles joined by shared edges), unrepaired
    (trimesh's own ``split`` would fill the holes of open surfaces)."""
    import trimesh  # noqa: PLC0415

    components = trimesh.graph.connected_components(mesh.face_adjacency, nodes=np.arange(len(mesh.faces)),
                                                    engine="scipy")
    return mesh.submesh(components, only_watertight=False, repair=False, append=False)


def _without_degenerate_triangles(mesh):
    """The mesh without triangles of no area (collinear or repeated corners) and without repeated triangles:
    neither bounds anything, and both break the hulls and normals downstream."""
    keep = mesh.nondegenerate_faces(height=1e-12 * max(float(np.linalg.norm(mesh.extents)), 1e-300))
    keep &= mesh.unique_faces()
    if keep.all():
        return mesh
    mesh = mesh.copy()
    mesh.update_faces(keep)
    mesh.remove_unreferenced_vertices()
    return mesh


def _flat(body):
    """bool: the body's vertices lie in one plane (or a line): it has no volume to hold."""
    centred = np.asarray(body.vertices, dtype=float) - body.vertices.mean(axis=0)
    singular = np.linalg.svd(centred, compute_uv=False)
    return len(singular) < 3 or singular[2] <= 1e-9 * max(singular[0], 1e-300)


def _bodies_named(numbers):
    listed = ", ".join(map(str, numbers[:_NOTES_LISTED])) + (", ..." if len(numbers) > _NOTES_LISTED else "")
    return f"body {listed} is" if len(numbers) == 1 else f"{len(numbers)} bodies ({listed}) are"


def _surface_on_hull(body, tolerance=1e-9):
    """bool: every triangle of a closed body lies in a face of its convex hull (so the body is its hull),
    whatever the triangles' winding."""
    from scipy.spatial import ConvexHull  # noqa: PLC0415

    vertices = np.asarray(body.vertices, dtype=float)
    planes = ConvexHull(vertices).equations
    scale = tolerance * max(float(np.ptp(vertices, axis=0).max()), 1e-300)
    on_hull = np.zeros(len(body.faces), dtype=bool)
    corners = vertices[np.asarray(body.faces)]
    for chunk in np.array_split(np.arange(len(corners)), max(1, len(corners) * len(planes) // 2_000_000)):
        off = np.abs(corners[chunk] @ planes[:, :3].T + planes[:, 3]).max(axis=1)  # (c, F)
        on_hull[chunk] = (off <= scale).any(axis=1)
    return bool(on_hull.all())


def _boundary_edge_share(body):
    """float: the share of a body's edges that only one triangle uses."""
    edges = np.sort(body.edges, axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return float((counts == 1).sum()) / max(len(counts), 1)


def convex_pieces(
    path: str | os.PathLike[str], mesh: "trimesh.Trimesh", use_cache: bool = True
) -> MeshDecomposition:
    """The decomposition of a mesh file (:func:`decompose_mesh`), from the cache when it holds it.

    Parameters
    ----------
    path : Path
        The mesh file (its bytes key the cache).
    mesh : trimesh.Trimesh
        The mesh loaded from ``path``.
    use_cache : bool
        ``False`` recomputes the decomposition and writes no cache.

    Returns
    -------
    decomposition : MeshDecomposition
    """
    path = Path(path)
    if not use_cache:
        return decompose_mesh(mesh)
    key = _cache_key(path)
    in_user_cache = user_cache_dir() / f"{key}.convex.npz"
    for cache_file in (_beside(path), in_user_cache):
        decomposition = _read_cache(cache_file, key)
        if decomposition is not None:
            return decomposition
    decomposition = decompose_mesh(mesh)
    with contextlib.suppress(OSError):  # a read-only home only costs the decomposition next time
        _write_cache(in_user_cache, key, decomposition)
    return decomposition


def write_cache_beside(path: str | os.PathLike[str]) -> Path:
    """Decompose a mesh file and store its pieces beside it, to ship with it.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    cache_file : Path
    """
    path = Path(path)
    cache_file = _beside(path)
    _write_cache(cache_file, _cache_key(path), decompose_mesh(load_mesh_file(path)))
    return cache_file
