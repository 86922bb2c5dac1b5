run: ppo/reach_site_features/1
num_timesteps: 1007616
wall_time_s: 3262.7
segments: 2
finished_at: '2026-12-23T15:48:09+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
