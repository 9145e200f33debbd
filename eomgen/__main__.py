"""``python -m eomgen``: the eomgen command line."""

from __future__ import annotations

import sys

from eomgen.cli import main

if __name__ == "__main__":
    sys.exit(main())
