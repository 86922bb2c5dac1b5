"""Tests of the benchmark scripts (benchmarks/), on inputs whose results are known by hand."""
