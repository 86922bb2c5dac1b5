run: trpo/reach_duplo_features/1
num_timesteps: 100352
wall_time_s: 342.9
segments: 2
finished_at: '2026-12-15T17:11:43+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
