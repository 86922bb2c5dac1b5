"""What every command shares, the bottom floor (it imports nothing else of the harness).

Typed one-line errors and the CLI boundary, "did you mean", flags declared as dataclass
fields, ``--device``, ``--num-threads`` and SIGTERM as a clean stop.
"""
