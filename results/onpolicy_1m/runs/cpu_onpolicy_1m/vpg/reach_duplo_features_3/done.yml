run: vpg/reach_duplo_features/2
num_timesteps: 1000000
wall_time_s: 6166.8
segments: 1
finished_at: '2026-12-23T20:39:55+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
