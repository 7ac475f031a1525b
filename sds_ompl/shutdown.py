"""Ending a process that used OMPL: flush, then skip the interpreter's teardown.

OMPL's bindings print "nanobind: leaked N instances" lines at exit for objects still referenced from C++;
they are harmless but would bury a command's own output.
"""

import os
import sys
from typing import NoReturn

__all__ = ["exit_now"]


def exit_now(status: int) -> NoReturn:
    """Flush stdout and stderr and end the process with ``status``, without the interpreter's teardown."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
