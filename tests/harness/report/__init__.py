"""Tests of harness/report/: tables, curves, inputs, one run, the reference check."""
