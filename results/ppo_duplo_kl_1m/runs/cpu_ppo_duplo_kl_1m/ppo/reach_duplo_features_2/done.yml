run: ppo/reach_duplo_features/1
num_timesteps: 1001472
wall_time_s: 5156.6
segments: 2
finished_at: '2026-12-24T04:15:29+00:00'
commit: d2282edc49e1a89736f9d62166e04e882e8a1230
host: vm
