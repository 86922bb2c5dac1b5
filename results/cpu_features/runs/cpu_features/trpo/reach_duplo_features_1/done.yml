run: trpo/reach_duplo_features/0
num_timesteps: 100352
wall_time_s: 340.0
segments: 1
finished_at: '2026-12-15T13:26:17+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
