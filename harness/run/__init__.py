"""One training run, resolved once.

``harness.train``'s flags (:mod:`harness.run.args`), resolved once into a
:class:`~harness.run.resolved.ResolvedRun`, built into envs and a model
(:mod:`harness.run.experiment`), tracked, checkpointed and resumed.
"""
