"""``python -m priorlab`` is the ``priorlab`` command."""

import sys

from priorlab.cli import main

sys.exit(main())
