run: ppo/reach_duplo_features/5
num_timesteps: 501760
wall_time_s: 2437.5
segments: 1
finished_at: '2026-12-24T02:19:58+00:00'
commit: 43bbd50e3adf871d3a8f05beda7cd0062f0d4523
host: vm
