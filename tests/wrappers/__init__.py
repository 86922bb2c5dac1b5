"""Tests of wrappers/: the tasks as gymnasium envs, on a fake dm_env and on real dm_control."""
