"""Sweeps: many runs from one file, resumable run by run, on local workers or Slurm.

``spec`` reads sweep files, ``worker`` trains one run of a sweep (resuming it from its last
checkpoint), ``state`` reads what the run folders say, ``backends`` launches workers (a local
process pool, or Slurm through submitit). ``python -m harness.sweep`` is the command line.
"""
