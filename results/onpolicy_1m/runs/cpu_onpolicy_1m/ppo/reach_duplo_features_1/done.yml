run: ppo/reach_duplo_features/0
num_timesteps: 1001472
wall_time_s: 6041.3
segments: 3
finished_at: '2026-12-23T22:52:02+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
