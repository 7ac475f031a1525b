"""``python -m sds_ompl.cli``: the ``sds-ompl`` command line."""

from . import console_main

console_main()
