"""`python -m petri_imitation ...`: the `petri-imitation` command, from this checkout's code."""

import sys

from petri_imitation.cli.main import main

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
