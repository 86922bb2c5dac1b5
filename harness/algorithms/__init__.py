"""The algorithms: one registry entry per ``--algo`` name, built-in or plug-in.

The registry, the classes behind its entries, the rules each algorithm's hyperparameters
must follow, and Optuna's search spaces.
"""
