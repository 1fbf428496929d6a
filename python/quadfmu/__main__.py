"""``python -m quadfmu``: the paper's scenarios through the FMUs (see :mod:`quadfmu.report`)."""

import sys

from .report import main

sys.exit(main())
