"""Tests of harness/records/: run records, YAML, atomic writes, Optuna storages."""
