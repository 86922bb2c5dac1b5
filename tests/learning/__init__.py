"""Learning tests (marker learning): an agent must beat a baseline or reach a score."""
