run: vpg/reach_site_features/0
num_timesteps: 100000
wall_time_s: 631.7
segments: 3
finished_at: '2026-12-22T10:43:19+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
