"""Tests of harness/config/: hyperparameter entries, values, normalisation."""
