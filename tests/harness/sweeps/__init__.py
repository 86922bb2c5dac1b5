"""Tests of harness/sweeps/ and the sweep command: local workers and a live Slurm cluster."""
