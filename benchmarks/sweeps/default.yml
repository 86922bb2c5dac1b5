# The same grid under the default protocol (our recommended settings): 7 algorithms x 9 pixel
# tasks x 5 seeds, each run at its protocol entry's budget.
name: default
description: the paper's grid, default protocol, seeds 0-4
protocol: default
algos: [vpg, trpo, ppo, ddpg, td3, sac, drqv2]
tasks: [place_brick, place_cradle, reach_duplo, reach_site, lift_large_box, lift_brick, stack_2_bricks,
        stack_2_bricks_moveable_base, reassemble_5_bricks_random_order]
seeds: [0, 1, 2, 3, 4]
n_timesteps: protocol
eval: {freq: 20000, episodes: 10, n_envs: 1}
checkpoint_freq: 20000
