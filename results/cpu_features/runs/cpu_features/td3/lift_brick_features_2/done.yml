run: td3/lift_brick_features/1
num_timesteps: 100000
wall_time_s: 1328.5
segments: 1
finished_at: '2026-12-15T21:57:29+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
