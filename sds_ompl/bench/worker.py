"""One scene of a campaign in a process of its own, started with ``python -m sds_ompl.bench.worker``.

Dask's workers are daemonic processes, which may not start ``multiprocessing`` children; a plain
subprocess is allowed, so a Dask task runs the scene through this module.  The scene's rows go to a JSON
file named on the command line; the logs and paths are written into the campaign folder as usual.
"""

import json
import sys

from ..shutdown import exit_now
from .harness import _worker

__all__ = ["main"]


def main(argv=None) -> int:
    """``worker.py SCENE_FILE CAMPAIGN_JSON OUT_DIR SEED ROWS_JSON``: run the scene, write its rows."""
    scene_file, campaign_json, out_dir, seed, rows_file = sys.argv[1:] if argv is None else argv
    name, rows = _worker(scene_file, json.loads(campaign_json), out_dir, int(seed))
    with open(rows_file, "w") as stream:
        json.dump({"scene": name, "rows": rows}, stream)
    return 0


if __name__ == "__main__":
    exit_now(main())
