run: ppo/reach_duplo_features/0
num_timesteps: 1001472
wall_time_s: 4431.2
segments: 1
finished_at: '2026-12-24T02:57:52+00:00'
commit: d2282edc49e1a89736f9d62166e04e882e8a1230
host: vm
