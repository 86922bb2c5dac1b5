run: vpg/reach_site_features/101
num_timesteps: 301056
wall_time_s: 2137.9
segments: 1
finished_at: '2026-12-22T14:21:57+00:00'
commit: 7472bf15fc7070706b1439f89410594b41ec1f77
host: vm
