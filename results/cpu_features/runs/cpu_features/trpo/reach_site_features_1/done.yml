run: trpo/reach_site_features/0
num_timesteps: 100352
wall_time_s: 486.4
segments: 1
finished_at: '2026-12-15T10:54:01+00:00'
commit: 93768cd36c92ffcaaac1f15c07e9ead5459351dc
host: vm
