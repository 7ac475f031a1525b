"""Mesh obstacles: loading through trimesh and cached convex decomposition.

The energy model (eqs. 1-5) and FCL's penetration queries both need convex
solids, so a non-convex mesh is split into convex pieces with CoACD.  The
split takes seconds, so the pieces are cached, keyed by the mesh file's bytes
and the decomposition settings.  They are looked up first beside the mesh
(``arch.stl.convex.npz``, which lets a repository ship them, see
:func:`write_cache_beside`), then in the user cache (``$SDS_OMPL_CACHE`` or
``~/.cache/sds_ompl``), which is where new decompositions are written, so that
loading a scene never adds files to the user's mesh folders.
"""

import contextlib
import hashlib
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "MESH_SEAM_CLOSURE",
    "DECOMPOSITION_THRESHOLD",
    "load_mesh_file",
    "user_cache_dir",
    "convex_pieces",
    "write_cache_beside",
]

#: CoACD concavity threshold; lower gives more, tighter pieces.
DECOMPOSITION_THRESHOLD = 0.05
_DECOMPOSITION_SEED = 0
_CACHE_FORMAT = 1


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
    digest.update(f"coacd:{DECOMPOSITION_THRESHOLD}:{_DECOMPOSITION_SEED}:{_CACHE_FORMAT}".encode())
    return digest.hexdigest()


def _read_cache(cache_file, key):
    try:
        with np.load(cache_file, allow_pickle=False) as data:
            if str(data["key"]) != key:
                return None
            counts = data["counts"]
            stacked = data["vertices"]
    except (OSError, KeyError, ValueError):
        return None
    return np.split(stacked, np.cumsum(counts)[:-1])


def _write_cache(cache_file, key, pieces):
    cache_file.parent.mkdir(parents=True, exist_ok=True)
    temporary = cache_file.with_name(cache_file.name + f".{os.getpid()}.tmp.npz")
    np.savez(
        temporary,
        key=np.array(key),
        counts=np.array([len(piece) for piece in pieces]),
        vertices=np.concatenate(pieces),
    )
    os.replace(temporary, cache_file)  # atomic: a reader never sees half a file


def _decompose(mesh):
    if mesh.is_convex:
        return [np.asarray(mesh.vertices, dtype=float)]
    import coacd  # noqa: PLC0415 - CoACD loads only when a mesh is not in the cache

    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)),
        threshold=DECOMPOSITION_THRESHOLD,
        seed=_DECOMPOSITION_SEED,
    )
    return [np.asarray(vertices, dtype=float) for vertices, _ in parts]


def convex_pieces(
    path: str | os.PathLike[str], mesh: "trimesh.Trimesh", use_cache: bool = True
) -> list[NDArray[np.float64]]:
    """Vertices of the convex pieces of a mesh, in the mesh file's own frame.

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
    pieces : list of (m_i, 3) float
    """
    path = Path(path)
    if not use_cache:
        return _decompose(mesh)
    key = _cache_key(path)
    in_user_cache = user_cache_dir() / f"{key}.convex.npz"
    for cache_file in (_beside(path), in_user_cache):
        pieces = _read_cache(cache_file, key)
        if pieces is not None:
            return pieces
    pieces = _decompose(mesh)
    with contextlib.suppress(OSError):  # a read-only home only costs the decomposition next time
        _write_cache(in_user_cache, key, pieces)
    return pieces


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
    _write_cache(cache_file, _cache_key(path), _decompose(load_mesh_file(path)))
    return cache_file
