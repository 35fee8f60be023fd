"""``python -m sandbox`` is the ``crash-sandbox`` command."""

import sys

from sandbox.cli import main

sys.exit(main())
