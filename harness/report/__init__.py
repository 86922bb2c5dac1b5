"""Turn run folders into the paper's table and figures, with baselines and honest aggregates.

``python -m harness.report -f LOGS -o OUT`` (:mod:`harness.report.cli`). One module per job:

- :mod:`~harness.report.runs`: reading finished run folders and grouping their seeds into cells;
- :mod:`~harness.report.stats`: means over seeds, ranks, matched budgets, IQM and intervals;
- :mod:`~harness.report.reference`: the random/zero-action baselines and the paper's Table II;
- :mod:`~harness.report.curves`: learning-curve data (moving averages, seed bands, paper blocks);
- :mod:`~harness.report.tables`: Markdown and CSV tables, provenance, summary verdicts;
- :mod:`~harness.report.plots`: the figures;
- :mod:`~harness.report.build`: writing every file of a report.
"""

from __future__ import annotations

from harness.report.cli import main

__all__ = ["main"]
