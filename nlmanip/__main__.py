"""`python -m nlmanip` is the `nlmanip` command."""

import sys

from nlmanip.cli import main

sys.exit(main())
