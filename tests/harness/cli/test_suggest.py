"""Suggestions for misspelt names by edit distance, and the unknown-hyperparameter error that puts them first."""

from __future__ import annotations

import pytest

from harness.cli.suggest import closest, edit_distance, suggestion
from harness.config.entries import unknown_hyperparameter

TD3_KEYS = ["batch_size", "gamma", "learning_rate", "learning_starts", "n_envs", "n_steps", "tau", "train_freq"]


@pytest.mark.parametrize(
    ("a", "b", "distance"),
    [("kitten", "sitting", 3), ("", "", 0), ("ab", "", 2), ("tua", "tau", 1), ("n_epochs", "n_steps", 5)],
)
def test_edit_distance(a: str, b: str, distance: int) -> None:
    assert edit_distance(a, b) == edit_distance(b, a) == distance


def test_closest_is_nearest_first_and_only_when_near() -> None:
    assert closest("learning_rat", TD3_KEYS) == ["learning_rate"]
    assert closest("Gamma", TD3_KEYS) == ["gamma"]  # case ignored
    assert closest("tua", TD3_KEYS) == ["tau"]  # a swap is one edit
    # difflib's ratio offers n_steps for n_epochs; five edits in eight letters is no typo.
    assert closest("n_epochs", TD3_KEYS) == []
    assert closest("learning_strats", TD3_KEYS) == ["learning_starts"]
    assert closest("ab", ["ac", "ad", "bb", "abcdef"], n=2) == ["ac", "ad"]  # ties in the order given
    assert suggestion("batchsize", TD3_KEYS) == " Did you mean: 'batch_size'?" and suggestion("xyz", TD3_KEYS) == ""


def test_an_unknown_hyperparameter_names_what_it_is_before_the_list() -> None:
    # Issue 41: the suggestion came at the end of a 600-character list, and n_epochs on TD3 got n_steps.
    error = str(unknown_hyperparameter("td3", "n_epochs", TD3_KEYS))
    assert error.startswith("unknown hyperparameter 'n_epochs' for td3: on-policy ppo takes it, not td3. td3 takes: [")
    assert "n_steps'?" not in error
    error = str(unknown_hyperparameter("ppo", "learning_starts", ["batch_size", "n_epochs", "n_steps"]))
    assert error.startswith("unknown hyperparameter 'learning_starts' for ppo: off-policy ddpg, td3, sac, drqv2,")
    assert str(unknown_hyperparameter("td3", "learning_rat", TD3_KEYS)).startswith(
        "unknown hyperparameter 'learning_rat' for td3. Did you mean: 'learning_rate'? td3 takes: ['batch_size', "
    )
    assert str(unknown_hyperparameter("td3", "xyz", TD3_KEYS)).startswith("unknown hyperparameter 'xyz' for td3. td3 ")
