run: vpg/reach_site_features/102
num_timesteps: 301056
wall_time_s: 1047.6
segments: 1
finished_at: '2026-12-22T14:39:33+00:00'
commit: 7472bf15fc7070706b1439f89410594b41ec1f77
host: vm
