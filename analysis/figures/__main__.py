"""``python -m analysis.figures STUDY_DIR OUT_DIR [NAME ...]`` (:mod:`analysis.figures.draw`)."""

import sys

from .draw import main

sys.exit(main())
