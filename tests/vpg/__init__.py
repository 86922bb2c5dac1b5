"""Tests of vpg/: the algorithm against Spinning Up's arithmetic."""
