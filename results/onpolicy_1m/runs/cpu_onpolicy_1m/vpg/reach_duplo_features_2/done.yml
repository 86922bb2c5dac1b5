run: vpg/reach_duplo_features/1
num_timesteps: 1000000
wall_time_s: 6068.6
segments: 2
finished_at: '2026-12-23T18:57:00+00:00'
commit: fd342f3fd671e5fc35402db84bd75db100154ee1
host: vm
