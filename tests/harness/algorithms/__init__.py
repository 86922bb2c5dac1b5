"""Tests of harness/algorithms/: the registry, plug-ins, rules."""
