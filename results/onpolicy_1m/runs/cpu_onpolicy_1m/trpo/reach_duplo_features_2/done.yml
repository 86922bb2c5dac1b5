run: trpo/reach_duplo_features/1
num_timesteps: 1001472
wall_time_s: 6195.5
segments: 2
finished_at: '2026-12-23T19:55:23+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
