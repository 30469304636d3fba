"""``python -m biqs``: the same command line as ``biqs``."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
