run: ppo/reach_duplo_features/2
num_timesteps: 100352
wall_time_s: 393.0
segments: 1
finished_at: '2026-12-15T18:56:34+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
