run: sac/lift_brick_features/2
num_timesteps: 100000
wall_time_s: 2145.0
segments: 1
finished_at: '2026-12-15T22:56:47+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
