run: ppo/reach_site_features/2
num_timesteps: 1007616
wall_time_s: 3359.9
segments: 1
finished_at: '2026-12-23T17:39:32+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
