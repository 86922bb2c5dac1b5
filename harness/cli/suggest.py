"""Which allowed names a misspelt one was meant to be, by edit distance.

:func:`closest` ranks the allowed names by Damerau-Levenshtein distance (insertions, deletions,
substitutions and swaps of two neighbours each count one; case ignored), so an error can put
its suggestion first, before a long list of what is allowed. ``difflib``'s ratio (what
``harness.cli.errors.did_you_mean`` uses) rewards long shared runs of letters: it offers ``n_steps``
for ``n_epochs`` (4 edits apart) and misses swaps in short names (``tua`` for ``tau``).

Imports nothing heavy: the sweep loader and reports may use it without torch.
"""

from __future__ import annotations

from collections.abc import Iterable


def edit_distance(a: str, b: str) -> int:
    """The optimal-string-alignment distance of ``a`` and ``b``: Levenshtein plus one-edit swaps of neighbours."""
    previous2: list[int] = []
    previous = list(range(len(b) + 1))
    for i, ca in enumerate(a, start=1):
        current = [i, *([0] * len(b))]
        for j, cb in enumerate(b, start=1):
            cost = 0 if ca == cb else 1
            current[j] = min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost)
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                current[j] = min(current[j], previous2[j - 2] + 1)
        previous2, previous = previous, current
    return previous[-1]


def max_edits(value: str) -> int:
    """How far a name may be from ``value`` and still be suggested: 1 edit per 3 letters, at least 1.

    Farther than that, a "did you mean" is a guess that misleads more often than it helps.
    """
    return max(1, len(value) // 3)


def closest(value: str, choices: Iterable[str], n: int = 3) -> list[str]:
    """The allowed names nearest to ``value`` (case ignored), nearest first, within :func:`max_edits`.

    :param value: the name given.
    :param choices: the allowed names (their order breaks ties).
    :param n: the most names to return.
    :return: at most ``n`` names, all at the smallest distance found; empty when none is near.
    """
    limit = max_edits(value)
    scored = [(edit_distance(value.lower(), str(c).lower()), index, str(c)) for index, c in enumerate(choices)]
    near = sorted(s for s in scored if s[0] <= limit)
    if not near:
        return []
    best = near[0][0]
    return [name for distance, _, name in near if distance == best][:n]


def suggestion(value: str, choices: Iterable[str]) -> str:
    """``" Did you mean: 'a'?"`` for the :func:`closest` names, or ``""`` when none is near."""
    near = closest(value, choices)
    return " Did you mean: " + ", ".join(repr(c) for c in near) + "?" if near else ""
