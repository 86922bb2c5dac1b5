"""Files and storages: what runs and studies keep on disk.

What a run records about itself (seed, versions, commit, machine), YAML read and written in
one place, atomic writes, and the Optuna storages a study's trials live in.
"""
