run: vpg/reach_site_features/1
num_timesteps: 100352
wall_time_s: 366.7
segments: 1
finished_at: '2026-12-22T15:17:22+00:00'
commit: f08f3a334db2aa7a96582220febc6c726bcce5de
host: vm
