"""drq_sac's hyperparameter files (``default/drq_sac.yml``): data only, found with ``importlib.resources``."""
