"""Mesh worlds: how fast they load, what they become, and how the planners do on them.

Worlds: the generated suite of ``sds_ompl.scene.mesh_world`` (``maze``, ``office``, ``forest``, ``apartment``,
seed ``--seed``) and two of the issue's load targets, built here: a 5,120-triangle icosphere and a soup of 300
small bodies of about 1,000 triangles (single-quad walls and tetrahedra).

For each world: the load (``load_scene``) in a fresh process with an empty decomposition cache, its wall time
and peak memory (the child's ``VmHWM``, imports included), the bodies (solid / surfaces) and convex pieces, and the load
again with the cache filled; then ``--runs`` plans per planner (``sds``, ``rrtconnect``, ``rrt``; thread-free
time limit ``--time-limit``), their median time, exact count, and how many exact paths cross a triangle of the
original mesh file (a Moller-Trumbore segment-triangle test written here, not the package's checker; the goal
is zero). A row per world: the table ``mesh_worlds``, saved (``.csv`` and ``.md``) in ``--out`` (default
``results/mesh_worlds``).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from sds_ompl.bench.tables import ResultTable, add_publish_option, make_out_folder, save_tables
from sds_ompl.query import plan, quiet_ompl, seed_ompl
from sds_ompl.scene import load_scene
from sds_ompl.scene.mesh_worlds import MESH_WORLDS, mesh_world
from sds_ompl.shutdown import exit_now

REPO = Path(__file__).resolve().parents[1]
DOCS_RESULTS = REPO / "docs" / "results"
PLANNERS = ("sds", "rrtconnect", "rrt")
WORLDS = (*MESH_WORLDS, "icosphere_5120", "soup_300_bodies")
_CHILD = """
import json, sys, time
from sds_ompl.scene import load_scene
started = time.perf_counter()
scene = load_scene(sys.argv[1])
seconds = time.perf_counter() - started
mesh = scene.obstacles[0]
peak = next(line for line in open("/proc/self/status") if line.startswith("VmHWM:"))  # this image's own peak
print(json.dumps({"load_s": seconds, "peak_mb": int(peak.split()[1]) / 1024,
                  "triangles": len(mesh.mesh.faces), "solid": mesh.solid_bodies, "surfaces": mesh.surface_bodies,
                  "pieces": len(mesh.pieces)}))
"""


def segments_cross_triangles(starts, ends, triangles):
    """(s,) bool: whether each segment meets any triangle (Moller-Trumbore; touching counts)."""
    low, high = triangles.min(axis=1), triangles.max(axis=1)
    crossed = np.zeros(len(starts), dtype=bool)
    for index, (start, end) in enumerate(zip(starts, ends)):
        near = np.all(low <= np.maximum(start, end) + 1e-12, axis=1) & \
            np.all(high >= np.minimum(start, end) - 1e-12, axis=1)
        a, b, c = (triangles[near, k] for k in range(3))
        direction, edge1, edge2 = end - start, b - a, c - a
        p = np.cross(direction, edge2)
        determinant = np.einsum("ij,ij->i", edge1, p)
        usable = np.abs(determinant) > 1e-14
        inverse = np.where(usable, 1.0 / np.where(usable, determinant, 1.0), 0.0)
        offset = start - a
        u = np.einsum("ij,ij->i", offset, p) * inverse
        q = np.cross(offset, edge1)
        v = (q @ direction) * inverse
        t = np.einsum("ij,ij->i", edge2, q) * inverse
        crossed[index] = bool(np.any(usable & (u >= -1e-12) & (v >= -1e-12) & (u + v <= 1 + 1e-12)
                                     & (t >= -1e-12) & (t <= 1 + 1e-12)))
    return crossed


def _extra_worlds(folder):
    """The icosphere and the 300-body soup, as scenes in ``folder``."""
    import trimesh

    worlds = []
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=2.0)
    rng = np.random.default_rng(0)
    parts = []
    for index in range(300):
        centre = rng.uniform(-9, 9, 3)
        if index % 2:
            corners = centre + rng.uniform(-0.5, 0.5, (4, 3))
            parts.append(trimesh.Trimesh(corners, [[0, 1, 2], [0, 2, 3]], process=False))
        else:
            parts.append(trimesh.Trimesh(centre + rng.uniform(-0.5, 0.5, (4, 3)), [[0, 2, 1], [0, 1, 3], [1, 2, 3],
                                                                                  [0, 3, 2]], process=False))
    soup = trimesh.util.concatenate(parts)
    for name, mesh, side in (("icosphere_5120", sphere, 5.0), ("soup_300_bodies", soup, 10.0)):
        mesh.export(folder / f"{name}.stl")
        document = {"name": name, "units": "m", "bounds": {"low": [-side] * 3, "high": [side] * 3},
                    "start": [-side + 0.5] * 3, "goal": [side - 0.5] * 3,
                    "obstacles": [{"type": "mesh", "file": f"{name}.stl"}]}
        (folder / f"{name}.yaml").write_text(yaml.safe_dump(document))
        worlds.append(folder / f"{name}.yaml")
    return worlds


def fresh_load(scene_path, cache):
    """dict: the child's load time, peak memory and what the mesh became, with an empty cache."""
    environment = dict(os.environ, SDS_OMPL_CACHE=str(cache))
    result = subprocess.run([sys.executable, "-c", _CHILD, str(scene_path)], capture_output=True, text=True,
                            env=environment, check=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="the generated worlds' seed (default 0)")
    parser.add_argument("--runs", type=int, default=5, help="plans per planner and world (default 5)")
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per plan (default 10)")
    parser.add_argument("--worlds", default=",".join(WORLDS),
                        help=f"comma-separated worlds of {', '.join(WORLDS)} (default: all)")
    parser.add_argument("--out", type=Path, default=Path("results/mesh_worlds"),
                        help="folder for the table mesh_worlds.csv and .md (default results/mesh_worlds)")
    add_publish_option(parser, DOCS_RESULTS)
    args = parser.parse_args(argv)
    chosen = args.worlds.split(",")
    unknown = [name for name in chosen if name not in WORLDS]
    if unknown:
        parser.error(f"--worlds: unknown {', '.join(unknown)} (known: {', '.join(WORLDS)})")
    make_out_folder(parser, args.out)
    quiet_ompl()
    seed_ompl(args.seed + 1)  # once a process: the runs follow OMPL's stream
    import trimesh

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        scenes = [mesh_world(kind, args.seed, folder) for kind in MESH_WORLDS if kind in chosen]
        scenes += [path for path in _extra_worlds(folder) if path.stem in chosen]
        os.environ["SDS_OMPL_CACHE"] = str(folder / "cache")
        table = ResultTable("mesh_worlds", [
            "world", "triangles", "bodies solid / surfaces", "pieces", "load s, fresh cache", "peak MB",
            "load s, cached", *(f"{name}: exact, ms median, crossing" for name in PLANNERS)])
        for scene_path in scenes:
            loaded = fresh_load(scene_path, folder / "cache")  # fills the cache this process then reads
            started = time.perf_counter()
            scene = load_scene(scene_path)
            cached = time.perf_counter() - started
            triangles = trimesh.load(scene_path.with_suffix(".stl"), force="mesh").triangles
            cells = []
            for name in PLANNERS:
                times, exact, crossing = [], 0, 0
                for _ in range(args.runs):
                    report = plan(scene, name, time_limit=args.time_limit)
                    times.append(1e3 * report["time_s"])
                    if report["status"] == "exact":
                        exact += 1
                        path = np.asarray(report["path"])
                        crossing += int(segments_cross_triangles(path[:-1], path[1:], triangles).any())
                cells.append(f"{exact}/{args.runs}, {np.median(times):.1f}, {crossing}")
            table.add(scene.name, f"{loaded['triangles']:,}", f"{loaded['solid']} / {loaded['surfaces']}",
                      loaded["pieces"], f"{loaded['load_s']:.1f}", f"{loaded['peak_mb']:.0f}", f"{cached:.2f}", *cells)
            print(f"{scene.name}: done", file=sys.stderr, flush=True)
    table.print()
    save_tables([table], args.out, args.publish)
    return 0


if __name__ == "__main__":
    exit_now(main())
