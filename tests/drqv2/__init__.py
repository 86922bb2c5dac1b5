"""Tests of drqv2/: the update against the reference's arithmetic, the frame replay, learning."""
