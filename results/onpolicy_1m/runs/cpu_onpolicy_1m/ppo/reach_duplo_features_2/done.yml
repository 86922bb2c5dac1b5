run: ppo/reach_duplo_features/1
num_timesteps: 1001472
wall_time_s: 5838.2
segments: 1
finished_at: '2026-12-23T23:48:48+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
