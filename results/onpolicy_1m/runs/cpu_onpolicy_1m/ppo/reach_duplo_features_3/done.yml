run: ppo/reach_duplo_features/2
num_timesteps: 1001472
wall_time_s: 5502.0
segments: 2
finished_at: '2026-12-24T00:52:33+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
