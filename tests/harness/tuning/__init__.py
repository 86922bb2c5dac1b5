"""Tests of harness/tuning/: the Optuna study of -optimize."""
