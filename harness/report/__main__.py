"""``python -m harness.report``: see :mod:`harness.report.cli`."""

from __future__ import annotations

import sys

from harness.report.cli import main

sys.exit(main())
