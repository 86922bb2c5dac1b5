"""Tests of harness/run/ and the train command: resolving, training, tracking, resuming."""
