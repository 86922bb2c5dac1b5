"""Tests of the RMBench harness."""
