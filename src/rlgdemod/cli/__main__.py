"""``python -m rlgdemod.cli``: the command, as the ``rlgdemod`` entry point runs it."""

import sys

from rlgdemod.cli.main import main

sys.exit(main())
