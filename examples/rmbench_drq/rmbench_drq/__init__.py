"""An example rmbench-sb3 plug-in: DrQ-style augmented SAC and an IMPALA CNN features extractor.

- ``rmbench_drq.drq_sac``: :class:`~rmbench_drq.drq_sac.DrQSAC`, SB3's SAC whose replay batches
  are randomly shifted (``--algo drq_sac``).
- ``rmbench_drq.impala``: :class:`~rmbench_drq.impala.ImpalaCNN` (``features_extractor_class: ImpalaCNN``).
- ``rmbench_drq.spec``: the registry entry; ``rules``, ``sampler`` and ``hyperparams``: what it names.

Nothing is imported here: the harness reads ``rmbench_drq.spec`` without torch (``harness.report``).
"""
