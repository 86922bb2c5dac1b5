"""Tests of harness/cli/ and of what every command shares: flags, help, errors, threads, signals."""
