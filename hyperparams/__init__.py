"""The bundled hyperparameter files: ``default/<algo>.yml`` and ``paper/<algo>.yml``.

A package with no code, so the files ship in the wheel and are found with
``importlib.resources`` wherever the project is installed (``harness.config.entries``).
"""
