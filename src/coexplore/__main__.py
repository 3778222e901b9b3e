"""``python3 -m coexplore ...``: the ``coexplore`` command (see :mod:`coexplore.cli`)."""
import sys

from coexplore.cli import main

if __name__ == "__main__":
    sys.exit(main())
