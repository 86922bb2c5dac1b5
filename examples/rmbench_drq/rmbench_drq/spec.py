"""The registry entry of ``--algo drq_sac`` (entry point group ``rmbench.algorithms``).

Kept light on purpose: ``harness.report`` reads every entry without importing torch, so this
module imports nothing but :mod:`harness.algorithms.registry`; the class, rules and sampler it names are
imported only when a run needs them.
"""

from __future__ import annotations

from harness.algorithms import registry

SPEC = registry.AlgoSpec(
    name="drq_sac",
    algorithm="rmbench_drq.drq_sac:DrQSAC",
    display="DrQ-SAC",
    family=registry.ACTOR_CRITIC,
    stochastic=True,
    off_policy=True,
    # The augmentation shifts images; on state vectors it would be plain SAC under another name.
    observations=("vision",),
    rules="rmbench_drq.rules:DRQ_SAC",
    hyperparams="rmbench_drq.hyperparams",
    sampler="rmbench_drq.sampler:sample_drq_sac",
    in_paper=False,
)
