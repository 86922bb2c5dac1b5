"""Tests of harness/agents/ and the evaluate command: loading, playing, baselines, published agents."""
