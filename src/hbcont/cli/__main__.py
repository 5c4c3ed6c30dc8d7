"""``python -m hbcont.cli``: the same as the ``hbcont`` command."""
import sys

from . import main

sys.exit(main())
