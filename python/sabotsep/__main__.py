"""`python -m sabotsep`: the same as the `sabotsep` command."""

import sys

from sabotsep.cli import main

if __name__ == "__main__":  # importing the module runs nothing
    sys.exit(main())
