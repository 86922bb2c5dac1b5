"""DrQ-v2 as a Stable-Baselines3 algorithm, with a replay buffer that stores each frame once.

- :class:`DrQV2` (``drqv2.drqv2``): the algorithm, an ``OffPolicyAlgorithm`` subclass.
- :data:`CnnPolicy` (``drqv2.policies``): its encoder, actor, double-Q critic and target.
- :class:`FrameStackReplayBuffer` (``drqv2.buffers``): frame-stack replay with n-step returns,
  usable as ``replay_buffer_class`` by SB3's SAC/TD3/DDPG as well.
- ``drqv2.augmentation`` (random shifts) and ``drqv2.schedules`` (exploration std schedules).
"""

from drqv2.buffers import FrameStackReplayBuffer
from drqv2.drqv2 import DrQV2
from drqv2.policies import CnnPolicy
from drqv2.schedules import ConstantSchedule, LinearSchedule, parse_schedule

__all__ = ["CnnPolicy", "ConstantSchedule", "DrQV2", "FrameStackReplayBuffer", "LinearSchedule", "parse_schedule"]
