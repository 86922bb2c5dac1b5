"""Tests of harness/, one folder per harness folder; here what no command may do."""
