run: vpg/reach_site_features/2
num_timesteps: 100352
wall_time_s: 384.0
segments: 1
finished_at: '2026-12-22T15:23:54+00:00'
commit: f08f3a334db2aa7a96582220febc6c726bcce5de
host: vm
