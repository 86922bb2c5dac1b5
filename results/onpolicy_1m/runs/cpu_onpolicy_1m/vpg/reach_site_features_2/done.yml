run: vpg/reach_site_features/1
num_timesteps: 1001472
wall_time_s: 3393.4
segments: 1
finished_at: '2026-12-23T14:26:41+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
