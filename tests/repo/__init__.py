"""Tests of the repository itself: import layers, old paths, docs, results, packaging, upstream contracts."""
