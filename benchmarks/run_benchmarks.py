"""The main job: the benchmark of the paper's scenes, and the paper's tables.

The script form of ``sds-ompl bench`` (same options; with no arguments: every
``scenes/paper_*.yaml``, planners sds, sds-var, sds-reduce, sds-0.01, rrt,
rrtconnect, irrt, 20 runs each, into ``results/``), followed by
``paper_tables.py`` (Tables 1-3 beside the paper, and figures) and
``arm_section4.py`` (the RV-2F-D on the Section 4 scene: which tool paths the arm can follow, its picture,
animation and MELFA-BASIC program) into the same folder unless ``--no-paper-tables`` is given.
"""

import sys
from pathlib import Path

import arm_section4
import paper_tables

from sds_ompl.cli import build_parser
from sds_ompl.cli import main as cli_main
from sds_ompl.shutdown import exit_now


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if "-h" in argv or "--help" in argv:
        print("usage: run_benchmarks.py [sds-ompl bench options] [--no-paper-tables]\n\n" + __doc__.strip() +
              "\n\n--no-paper-tables  run the benchmark only, without paper_tables.py and arm_section4.py\n\n"
              "The benchmark's own options (sds-ompl bench):")
        return cli_main(["bench", "--help"])
    tables = "--no-paper-tables" not in argv
    argv = [argument for argument in argv if argument != "--no-paper-tables"]
    status = cli_main(["bench", *argv])
    if status or not tables:
        return status
    options = build_parser().parse_args(["bench", *argv])
    status = paper_tables.main(
        ["--out", str(options.out), "--plots", str(Path(options.out) / "plots"), "--seed", str(options.seed)]
    )
    if status:
        return status
    return arm_section4.main(["--out", str(options.out), "--seed", str(options.seed)])


if __name__ == "__main__":
    exit_now(main())  # skips the teardown, whose nanobind "leaked" lines would bury the output
