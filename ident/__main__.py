"""`python -m shipident` is the `shipident` command."""

import sys

from .cli import main

sys.exit(main())
