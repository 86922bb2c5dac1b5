"""Tests of the CUDA paths (marker gpu): skipped where torch sees no CUDA device."""
