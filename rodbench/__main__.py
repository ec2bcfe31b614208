"""``python -m rodbench``: see :mod:`rodbench.cli`."""

import sys

from rodbench.cli import main

if __name__ == "__main__":
    sys.exit(main())
