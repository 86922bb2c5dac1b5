run: vpg/reach_site_features/102
num_timesteps: 300000
wall_time_s: 1215.2
segments: 1
finished_at: '2026-12-22T14:59:56+00:00'
commit: 7472bf15fc7070706b1439f89410594b41ec1f77
host: vm
