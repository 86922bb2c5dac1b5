run: ppo/reach_site_features/0
num_timesteps: 100352
wall_time_s: 548.7
segments: 1
finished_at: '2026-12-15T11:01:49+00:00'
commit: 93768cd36c92ffcaaac1f15c07e9ead5459351dc
host: vm
