run: ppo/reach_duplo_features/4
num_timesteps: 501760
wall_time_s: 2584.1
segments: 1
finished_at: '2026-12-24T01:39:15+00:00'
commit: 43bbd50e3adf871d3a8f05beda7cd0062f0d4523
host: vm
