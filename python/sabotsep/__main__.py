"""`python -m sabotsep`: the same as the `sabotsep` command."""

import sys

from sabotsep.cli import main

sys.exit(main())
