run: vpg/reach_site_features/1
num_timesteps: 100000
wall_time_s: 543.8
segments: 1
finished_at: '2026-12-22T11:16:51+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
