"""harness.report on synthetic run folders whose numbers are known by hand."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from harness import report
from harness.algorithms import registry
from harness.cli.errors import ConfigError
from harness.report import reference_curves
from harness.report.build import build_report
from harness.report.curves import block_returns, moving_average, panel_order, paper_band, seed_band
from harness.report.plots import algo_bars_figure, plot_algo_bars
from harness.report.reference import load_paper
from harness.report.runs import PAPER_ALGOS, algos_for, group, load_runs, paper_task
from harness.report.stats import (
    Cell,
    aggregates,
    algo_means,
    beats,
    cell,
    cell_interval,
    final_scores,
    iqm_with_ci,
    mean_interval,
    mer_cells,
    ranks,
)
from harness.report.tables import final_markdown

ENV = {"task": "reach_site_features", "observation": "features", "frame_stack": 1, "action_repeat": 2}


def make_run(
    root: Path,
    algo: str,
    task: str,
    seed: int,
    episodes: list[Any],
    evals: list[tuple[int, list[float]]] | None = None,
    status: str = "finished",
    exp_id: int | None = None,
) -> Path:
    """Write a run folder in rl-zoo's layout: monitor file(s), evaluations.npz and run.yml.

    ``episodes`` is one env's (return, length) list, or one list per env.
    """
    exp_id = exp_id if exp_id is not None else seed + 1
    folder = root / algo / f"{task}_{exp_id}"
    (folder / task).mkdir(parents=True)
    per_env: list[list[tuple[float, int]]] = episodes if episodes and isinstance(episodes[0], list) else [episodes]
    t = 0.0
    steps = 0
    for rank, env_episodes in enumerate(per_env):
        lines = ['#{"t_start": 0, "env_id": "x"}', "r,l,t"]
        for i, (ret, length) in enumerate(env_episodes):
            # interleave envs in time: env k's episode i ends at t = i + k/10
            t = i + rank / 10
            lines.append(f"{ret},{length},{t}")
            steps += length
        (folder / f"{rank}.monitor.csv").write_text("\n".join(lines) + "\n")
    if evals:
        np.savez(
            folder / "evaluations.npz",
            timesteps=np.array([s for s, _ in evals]),
            results=np.array([r for _, r in evals]),
            ep_lengths=np.ones((len(evals), len(evals[0][1]))),
        )
    record: dict[str, Any] = {
        "status": status,
        "algo": algo,
        "task": task,
        "seed": seed,
        "num_timesteps": steps,
        "env": {**ENV, "task": task},
        "git": {"commit": "abc1234567890", "dirty": False},
        "machine": {"hostname": "test", "cpus": 2, "cuda": None, "torch_threads": 1},
        "wall_time_s": 60.0,
    }
    (folder / task / "run.yml").write_text(yaml.safe_dump(record))
    return folder


def test_mer_is_the_mean_of_training_episodes_then_mean_and_population_std_over_seeds(tmp_path: Path) -> None:
    make_run(tmp_path, "sac", "reach_site_features", 0, [(1.0, 10), (2.0, 10), (3.0, 10)])
    make_run(tmp_path, "sac", "reach_site_features", 1, [(4.0, 10), (5.0, 10)])
    runs, skipped = load_runs(tmp_path)
    assert skipped == []
    mer = mer_cells(group(runs))
    c = mer["reach_site_features"]["sac"]
    # seed MERs 2.0 and 4.5 -> mean 3.25, population std 1.25
    assert c.mean == pytest.approx(3.25)
    assert c.std == pytest.approx(1.25)
    assert c.n == 2


def test_several_monitor_files_are_merged_in_time_order(tmp_path: Path) -> None:
    # env 0 ends episodes at t=0,1; env 1 at t=0.1,1.1 -> order r=1,10,2,20
    make_run(tmp_path, "ppo", "reach_site_features", 0, [[(1.0, 5), (2.0, 5)], [(10.0, 7), (20.0, 7)]])
    (run,), _ = load_runs(tmp_path)
    np.testing.assert_array_equal(run.returns, [1.0, 10.0, 2.0, 20.0])
    np.testing.assert_array_equal(run.episode_end, [5, 12, 17, 24])
    assert run.mer == pytest.approx(8.25)


def test_unfinished_and_empty_runs_are_skipped_with_a_reason(tmp_path: Path) -> None:
    make_run(tmp_path, "sac", "reach_site_features", 0, [(1.0, 10)], status="running")
    make_run(tmp_path, "sac", "reach_site_features", 1, [])
    make_run(tmp_path, "td3", "reach_site_features", 0, [(1.0, 10)])
    runs, skipped = load_runs(tmp_path)
    assert [r.algo for r in runs] == ["td3"]
    assert len(skipped) == 2
    assert any("status 'running'" in s for s in skipped)
    assert any("no finished training episode" in s for s in skipped)


def test_ranks_mark_the_best_three_and_ties_share_a_rank() -> None:
    cells = {a: Cell(m, 0.0, 1) for a, m in {"a": 1.0, "b": 5.0, "c": 3.0, "d": 5.0, "e": 0.5}.items()}
    assert ranks(cells) == {"b": 1, "d": 1, "c": 3}


def test_final_performance_uses_the_matched_budget(tmp_path: Path) -> None:
    make_run(tmp_path, "sac", "reach_site_features", 0, [(1.0, 10)], evals=[(1000, [1.0, 3.0]), (2000, [10.0, 10.0])])
    make_run(tmp_path, "td3", "reach_site_features", 0, [(1.0, 10)], evals=[(1000, [4.0, 6.0])])
    finals = final_scores(group(load_runs(tmp_path)[0]))
    budget, scores = finals["reach_site_features"]
    assert budget == 1000  # td3 stopped evaluating at 1000, so sac is compared there too
    assert scores == {"sac": [2.0], "td3": [5.0]}


def test_a_final_window_averages_the_last_evaluations_at_the_matched_budget(tmp_path: Path) -> None:
    evals = [(1000, [0.0, 2.0]), (2000, [4.0, 4.0]), (3000, [10.0, 20.0]), (4000, [99.0, 99.0])]
    make_run(tmp_path, "sac", "reach_site_features", 0, [(1.0, 10)], evals=evals)
    make_run(tmp_path, "td3", "reach_site_features", 0, [(1.0, 10)], evals=evals[:3])
    grouped = group(load_runs(tmp_path)[0])
    # The budget is td3's last evaluation (3000), so sac's 4000 is outside every window.
    assert final_scores(grouped, 2)["reach_site_features"] == (3000, {"sac": [9.5], "td3": [9.5]})
    three = final_scores(grouped, 3)["reach_site_features"][1]
    assert three == {"sac": [pytest.approx(20 / 3)], "td3": [pytest.approx(20 / 3)]}  # (1 + 4 + 15) / 3
    assert final_scores(grouped)["reach_site_features"][1] == {"sac": [15.0], "td3": [15.0]}
    # A seed with fewer evaluations than the window is left out, not averaged over fewer.
    assert final_scores(grouped, 4)["reach_site_features"][1] == {"sac": [], "td3": []}


def test_the_final_window_is_named_in_final_md_and_checked_by_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    evals = [(10, [1.0]), (20, [3.0])]
    make_run(tmp_path / "logs", "vpg", "reach_site_features", 0, [(1.0, 10)], evals=evals)
    out = tmp_path / "o"
    argv = ["-f", str(tmp_path / "logs"), "-o", str(out), "--baseline-episodes", "0"]
    assert report.main([*argv, "--final-window", "2"]) == 0
    assert "mean of its last 2 evaluations" in (out / "final.md").read_text()
    assert "| 20 | vpg | 2.000 ± 0.000 |" in (out / "final.md").read_text()
    assert report.main(argv) == 0
    assert "last 1 evaluations" not in (out / "final.md").read_text()
    assert "| 20 | vpg | 3.000 ± 0.000 |" in (out / "final.md").read_text()
    capsys.readouterr()
    assert report.main([*argv, "--final-window", "0"]) == 2
    assert "--final-window must be an integer >= 1, got 0" in capsys.readouterr().err


def test_iqm_matches_the_hand_computed_trimmed_mean_and_a_naive_stratified_bootstrap() -> None:
    scores = np.array([[1.0, 5.0], [2.0, 6.0], [3.0, 7.0], [4.0, 8.0]])  # 4 runs x 2 tasks
    assert iqm_with_ci(scores, reps=100)[0] == pytest.approx(4.5)  # 1..8 less 2 at each end: mean(3,4,5,6)
    # A smoother case for the interval: 10 runs x 3 tasks, compared with the bootstrap done by
    # hand (resample runs within each task, IQM = mean of the middle 16 of 30, 2.5/97.5 percentiles).
    scores = np.random.default_rng(0).normal(size=(10, 3)) * [1.0, 2.0, 4.0] + [0.0, 5.0, 10.0]
    point, low, high = iqm_with_ci(scores, reps=4000, seed=0)
    assert point == pytest.approx(np.sort(scores.ravel())[7:23].mean())
    rng = np.random.default_rng(1)
    draws = []
    for _ in range(4000):
        sample = np.take_along_axis(scores, rng.integers(0, 10, size=(10, 3)), axis=0)
        draws.append(np.sort(sample.ravel())[7:23].mean())
    width = np.percentile(draws, 97.5) - np.percentile(draws, 2.5)
    assert low == pytest.approx(np.percentile(draws, 2.5), abs=0.05 * width)
    assert high == pytest.approx(np.percentile(draws, 97.5), abs=0.05 * width)
    assert low < point < high


def test_iqm_interval_collapses_when_every_run_scores_the_same() -> None:
    point, low, high = iqm_with_ci(np.full((3, 2), 7.0), reps=200)
    assert point == low == high == pytest.approx(7.0)


def test_aggregates_use_the_smallest_seed_count_and_requested_tasks() -> None:
    finals: dict[str, tuple[int | None, dict[str, list[float]]]] = {
        "a": (100, {"sac": [1.0, 2.0, 3.0], "td3": [1.0]}),
        "b": (100, {"sac": [4.0, 5.0]}),
    }
    aggs = {a.algo: a for a in aggregates(finals, reps=200)}
    assert aggs["sac"].tasks == ("a", "b")
    assert aggs["sac"].runs_per_task == 2
    assert aggs["sac"].iqm == pytest.approx(3.0)  # IQM of [1, 2, 4, 5] = mean(2, 4)
    assert aggs["td3"].tasks == ("a",)
    only = aggregates(finals, tasks=["a", "b"], reps=200)
    assert [a.algo for a in only] == ["sac"]  # td3 lacks task b


def test_moving_average_has_no_zero_padding_dip() -> None:
    np.testing.assert_allclose(moving_average(np.array([10.0, 10.0, 10.0]), window=10), [10.0, 10.0, 10.0])
    np.testing.assert_allclose(moving_average(np.array([0.0, 2.0, 4.0, 6.0]), window=2), [0.0, 1.0, 3.0, 5.0])


def test_seed_band_counts_only_seeds_that_reached_a_step(tmp_path: Path) -> None:
    make_run(tmp_path, "sac", "reach_site_features", 0, [(2.0, 10)] * 10)  # ends at step 100
    make_run(tmp_path, "sac", "reach_site_features", 1, [(4.0, 10)] * 5)  # ends at step 50
    runs, _ = load_runs(tmp_path)
    grid, mean, std, count = seed_band(runs, points=11)
    # x is in control steps: 100 agent steps at action repeat 2 are 200 control steps.
    np.testing.assert_array_equal(grid, np.arange(0, 201, 20))
    assert count[0] == 0 and np.isnan(mean[0])  # before any episode ended
    assert count[5] == 2 and mean[5] == pytest.approx(3.0) and std[5] == pytest.approx(1.0)
    assert count[10] == 1 and mean[10] == pytest.approx(2.0)


def test_bundled_paper_table_is_the_papers_table_ii() -> None:
    paper = load_paper()
    assert len(paper) == 9
    assert all(len(v) == 7 for v in paper.values())
    assert paper["reach_site"]["sac"].mean == pytest.approx(4.519)
    assert paper["reassemble_5_bricks_random_order"]["drqv2"].std == pytest.approx(2.912)


def test_report_on_partial_data_labels_it_and_writes_every_file(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    # sac: 2 seeds of different lengths; td3: one seed; no other algorithm; two tasks for sac.
    make_run(logs, "sac", "reach_site_features", 0, [(1.0, 100)] * 4, evals=[(200, [1.0]), (400, [3.0])])
    make_run(logs, "sac", "reach_site_features", 1, [(3.0, 100)] * 2, evals=[(200, [5.0])])
    make_run(logs, "td3", "reach_site_features", 0, [(9.0, 100)] * 4, evals=[(200, [2.0]), (400, [4.0])])
    make_run(logs, "sac", "reach_duplo_features", 0, [(0.5, 100)] * 4, evals=[(400, [0.5])])
    out = tmp_path / "out"
    path = build_report(logs, out, baseline_episodes=0, command="python -m harness.report -f logs -o out")
    text = path.read_text()
    for name in (
        "report.md",
        "mer.md",
        "mer.csv",
        "final.md",
        "final.csv",
        "iqm.csv",
        "curves.png",
        "training_curves.png",
        "bars.png",
    ):
        assert (out / name).stat().st_size > 0, name
    assert (out / "curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "budgets differ: 200-400" in text  # sac seeds ran 400 and 200 steps
    assert "(n=1)" in text  # td3 has one seed
    # Missing is judged against what the runs cover (no sweep file here): td3 ran on one task only.
    assert "reach_site_features: no runs of" not in text
    assert "reach_duplo_features: no runs of td3\n" in text
    assert "(1), (2), (3): the best three algorithms of the row" in text
    assert "from pixels, not comparable" in text  # the paper's rows beside state-vector runs
    assert "**9.000 ± 0.000 (n=1) (1)**" in text  # td3 is best on reach_site_features
    with (out / "mer.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    ours = {(r["task"], r["algo"]): r for r in rows if r["source"] == "ours"}
    assert float(ours["reach_site_features", "sac"]["mer_mean"]) == pytest.approx(2.0)  # seed MERs 1 and 3
    assert float(ours["reach_site_features", "sac"]["mer_std"]) == pytest.approx(1.0)
    assert ours["reach_site_features", "td3"]["rank"] == "1"
    assert any(r["source"] == "paper" and r["task"] == "reach_site" for r in rows)
    with (out / "final.csv").open() as handle:
        finals = list(csv.DictReader(handle))
    site = {(r["algo"], r["seed"]): float(r["final_return"]) for r in finals if r["task"] == "reach_site_features"}
    assert site == {("sac", "0"): 1.0, ("sac", "1"): 5.0, ("td3", "0"): 2.0}  # matched budget 200


def test_report_plays_baselines_with_the_runs_env_settings(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    make_run(logs, "sac", "reach_site_features", 0, [(1.0, 125)], evals=[(125, [1.0])])
    build_report(logs, tmp_path / "out", baseline_episodes=2)
    rows = list(csv.DictReader((tmp_path / "out" / "mer.csv").open()))
    from harness.agents.baselines import run_baseline

    expected = run_baseline(
        "zero", "reach_site_features", 2, 2_000_000, {"observation": "features", "frame_stack": 1, "action_repeat": 2}
    )
    zero = next(r for r in rows if r["algo"] == "zero")
    assert float(zero["mer_mean"]) == pytest.approx(expected.mean)
    assert zero["n_seeds"] == "2"


def test_cli_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert report.main(["-f", str(tmp_path / "missing"), "-o", str(tmp_path / "o")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert report.main(["-f", str(tmp_path / "empty"), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: no finished runs") and err.count("\n") == 1
    assert not (tmp_path / "o").exists()


def test_cli_writes_the_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    make_run(tmp_path / "logs", "vpg", "reach_site_features", 0, [(1.0, 10)], evals=[(10, [1.0])])
    assert report.main(["-f", str(tmp_path / "logs"), "-o", str(tmp_path / "o"), "--baseline-episodes", "0"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert "Generated by `python -m harness.report -f" in (tmp_path / "o" / "report.md").read_text()


def test_paper_rows_appear_once_per_paper_task(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    make_run(logs, "sac", "reach_site_features", 0, [(1.0, 10)], evals=[(10, [1.0])])
    make_run(logs, "sac", "reach_site", 0, [(1.0, 10)], evals=[(10, [1.0])])
    build_report(logs, tmp_path / "out", baseline_episodes=0)
    rows = list(csv.DictReader((tmp_path / "out" / "mer.csv").open()))
    paper = [r for r in rows if r["source"] == "paper"]
    assert sorted(r["algo"] for r in paper) == sorted(PAPER_ALGOS)  # reach_site's 7, not 14


def _set_record(folder: Path, task: str, **changes: Any) -> None:
    path = folder / task / "run.yml"
    record = yaml.safe_load(path.read_text())
    for key, value in changes.items():
        if key in ENV:
            record["env"][key] = value
        else:
            record[key] = value
    path.write_text(yaml.safe_dump(record))


def test_unlike_runs_are_split_into_labelled_rows_never_pooled(tmp_path: Path) -> None:
    task = "reach_site_features"
    a = make_run(tmp_path, "sac", task, 0, [(1.0, 10)], evals=[(10, [1.0])])
    b = make_run(tmp_path, "sac", task, 1, [(9.0, 10)], evals=[(10, [9.0])])
    c = make_run(tmp_path, "td3", task, 0, [(5.0, 10)], evals=[(10, [5.0])])
    _set_record(a, task, protocol="default", action_repeat=2)
    _set_record(b, task, protocol="default", action_repeat=1)
    _set_record(c, task, protocol="default", action_repeat=2)
    grouped = group(load_runs(tmp_path)[0])
    assert sorted(grouped) == [f"{task} [action_repeat=1]", f"{task} [action_repeat=2]"]
    assert sorted(grouped[f"{task} [action_repeat=2]"]) == ["sac", "td3"]
    assert [r.seed for r in grouped[f"{task} [action_repeat=1]"]["sac"]] == [1]
    assert paper_task(f"{task} [action_repeat=1]") == "reach_site"
    with pytest.raises(ConfigError, match=r"reach_site_features/sac: runs differ in action_repeat \(1, 2\)"):
        group(load_runs(tmp_path)[0], refuse_mixed=True)


def test_protocol_and_budget_split_rows_too(tmp_path: Path) -> None:
    task = "reach_site_features"
    _set_record(make_run(tmp_path, "sac", task, 0, [(1.0, 10)]), task, protocol="paper", n_timesteps=100)
    _set_record(make_run(tmp_path, "sac", task, 1, [(2.0, 10)]), task, protocol="default", n_timesteps=200)
    rows = sorted(group(load_runs(tmp_path)[0]))
    assert rows == [f"{task} [protocol=default, budget=200]", f"{task} [protocol=paper, budget=100]"]


def test_beats_random_needs_the_seed_interval_above_the_baseline_interval() -> None:
    baseline = Cell(mean=5.0, std=10.0, n=100, unit="episodes")
    # t(0.975, 99) = 1.984, sample std 10 * sqrt(100 / 99) = 10.05 -> interval up to 6.995
    assert cell_interval(baseline)[1] == pytest.approx(6.995, abs=1e-3)
    episodes = np.random.default_rng(0).normal(5.0, 10.0, size=100).tolist()
    assert cell_interval(cell(episodes, unit="episodes")) == pytest.approx(mean_interval(episodes), rel=1e-12)
    assert beats([20.0, 21.0, 22.0], baseline) == "yes"
    # Mean above the baseline, but the t-interval of 3 spread seeds reaches below 6.995.
    assert beats([2.0, 20.0, 38.0], baseline) == "no"
    # Above the baseline's mean, not above its interval: not beaten.
    assert beats([6.0, 6.5, 7.0], baseline) == "no"
    assert beats([50.0], baseline) == "n/a"
    low, high = mean_interval([2.0, 20.0, 38.0])
    # t(0.975, 2) = 4.303; sample std 18 -> half width 4.303 * 18 / sqrt(3) = 44.72
    assert (low, high) == pytest.approx((20.0 - 44.72, 20.0 + 44.72), abs=0.01)


def test_report_states_what_beats_the_baselines(tmp_path: Path) -> None:
    task = "reach_site_features"
    for seed, value in enumerate([40.0, 42.0, 44.0]):
        make_run(tmp_path, "td3", task, seed, [(value, 125)], evals=[(125, [value])])
    for seed, value in enumerate([0.0, 30.0, 1.0]):
        make_run(tmp_path, "ppo", task, seed, [(value, 125)], evals=[(125, [value])])
    path = build_report(tmp_path, tmp_path / "out", baseline_episodes=5)
    text = path.read_text()
    assert f"- {task} at 125 agent steps: beat both: td3; do not: ppo" in text
    assert "| td3 | 42.000 ± 1.633 |" in text and "| yes | yes |" in text
    # The rows "beats" compares against are in the table too, with their intervals.
    baseline_rows = [line for line in text.splitlines() if "(baseline) |" in line]
    assert [row.split(" | ")[2] for row in baseline_rows] == ["random (baseline)", "zero (baseline)"]
    assert all("| 5 ep. | — | — |" in row for row in baseline_rows)


def test_curves_share_one_axis_of_control_steps_whatever_the_action_repeat(tmp_path: Path) -> None:
    task = "reach_site"
    drq = make_run(tmp_path, "drqv2", task, 0, [(1.0, 125)] * 4)  # action repeat 2: 500 agent steps
    sac = make_run(tmp_path, "sac", task, 0, [(1.0, 250)] * 4)  # action repeat 1: 1000 agent steps
    _set_record(drq, task, action_repeat=2)
    _set_record(sac, task, action_repeat=1)
    runs = {r.algo: r for r in load_runs(tmp_path)[0]}
    np.testing.assert_array_equal(runs["drqv2"].control_end, runs["sac"].control_end)
    assert seed_band([runs["drqv2"]])[0][-1] == seed_band([runs["sac"]])[0][-1] == 1000


def test_paper_style_curve_is_2000_step_blocks_smoothed_over_ten(tmp_path: Path) -> None:
    # Action repeat 2, 125-step episodes: 250 control steps each, 8 per 2000-step block.
    returns = [float(i) for i in range(24)]
    make_run(tmp_path, "sac", "reach_site_features", 0, [(r, 125) for r in returns])
    make_run(tmp_path, "sac", "reach_site_features", 1, [(r + 2.0, 125) for r in returns[:16]])
    runs = sorted(load_runs(tmp_path)[0], key=lambda r: r.seed)
    blocks, values = block_returns(runs[0])
    np.testing.assert_array_equal(blocks, [1, 2, 3])
    np.testing.assert_allclose(values, [3.5, 11.5, 19.5])  # means of 0..7, 8..15, 16..23
    grid, mean, std, count = paper_band(runs)
    np.testing.assert_array_equal(grid, [1, 2, 3])
    # Seed 0 smoothed: 3.5, 7.5, 11.5; seed 1: 5.5, 9.5 (two blocks only).
    np.testing.assert_allclose(mean, [4.5, 8.5, 11.5])
    np.testing.assert_allclose(std, [1.0, 1.0, 0.0])
    np.testing.assert_array_equal(count, [2, 2, 1])


def test_paper_panel_order_and_titles() -> None:
    rows = ["reach_site", "lift_brick_features", "place_brick", "stack_3_bricks"]
    order = panel_order(rows, "paper")
    assert order == [
        ("place_brick", "(a) place brick"),
        ("lift_brick_features", "(b) lift brick (state features)"),
        ("reach_site", "(f) reach site"),
        ("stack_3_bricks", "stack_3_bricks"),
    ]
    assert panel_order(rows, "default")[0] == ("reach_site", "reach_site")
    assert panel_order(["reach_site [protocol=paper]"], "paper") == [
        ("reach_site [protocol=paper]", "(f) reach site [protocol=paper]")
    ]


def test_algo_bars_average_mer_over_tasks_and_say_when_tasks_differ(tmp_path: Path) -> None:
    mer = {
        "a": {"td3": Cell(10.0, 1.0, 3), "ppo": Cell(2.0, 0.0, 3)},
        "b": {"td3": Cell(20.0, 1.0, 2)},
    }
    stats = algo_means(mer)
    assert stats["td3"] == (15.0, 5.0, 2, 5)
    assert stats["ppo"] == (2.0, 0.0, 1, 3)
    path = plot_algo_bars(mer, {"a": {"random": Cell(1.0, 0.0, 10, unit="episodes")}}, tmp_path / "bars.png")
    assert path.stat().st_size > 1000


def test_report_writes_algo_bars_and_the_paper_style_curves(tmp_path: Path) -> None:
    for seed in range(2):
        make_run(tmp_path, "sac", "reach_site_features", seed, [(1.0, 125)] * 20, evals=[(2500, [1.0])])
    assert report.main(["-f", str(tmp_path), "-o", str(tmp_path / "out"), "--baseline-episodes", "0",
                        "--curve-style", "paper"]) == 0  # fmt: skip
    for name in ("algo_bars.png", "curves.png", "bars.png", "report.md"):
        assert (tmp_path / "out" / name).is_file(), name
    assert "algo_bars.png" in (tmp_path / "out" / "report.md").read_text()


def test_algo_bars_colours_families_and_hatching_read_back_from_the_figure() -> None:
    from harness.report.plots import _colors

    mer = {"a": {a: Cell(float(i), 0.0, 2) for i, a in enumerate(PAPER_ALGOS)}, "b": {"td3": Cell(1.0, 0.0, 2)}}
    baselines = {"a": {"random": Cell(3.0, 0.0, 10, unit="episodes"), "zero": Cell(1.0, 0.0, 10, unit="episodes")}}
    fig = algo_bars_figure(mer, baselines)
    ax = fig.axes[0]
    bars = [p for p in ax.patches if p.get_y() == 0 and p.get_width() > 0][: len(PAPER_ALGOS)]
    labels = [t.get_text().splitlines() for t in ax.get_xticklabels()]
    assert [lab[0] for lab in labels] == ["VPG", "TRPO", "PPO", "DDPG", "TD3", "SAC", "DrQ-v2"]
    assert [lab[1] for lab in labels] == ["policy opt."] * 3 + ["actor-critic"] * 4
    assert labels[4][2] == "2 tasks, 4 runs" and labels[0][2] == "1 task, 2 runs"
    # One colour per algorithm, the one every other figure gives it.
    colors = _colors(list(PAPER_ALGOS))
    for algo, bar in zip(PAPER_ALGOS, bars, strict=True):
        assert bar.get_facecolor()[:3] == pytest.approx(colors[algo][:3]), algo
        assert bool(bar.get_hatch()) == (algo in ("vpg", "trpo", "ppo", "sac")), algo
    assert bars[4].get_height() == pytest.approx((4.0 + 1.0) / 2)  # td3: mean over its two tasks
    baseline_lines = [line for line in ax.get_lines() if line.get_linestyle() in ("--", ":")]
    assert sorted(line.get_ydata()[0] for line in baseline_lines) == [1.0, 3.0]  # zero and random
    assert "tasks differ between algorithms" in ax.get_title()


def test_bar_errors_are_ranges_that_never_leave_the_values(tmp_path: Path) -> None:
    from harness.report.stats import algo_spread

    # Seeds 0, 0, 30: a std bar (mean 10, std 14.1) would reach below 0; the range is 0 to 30.
    c = cell([0.0, 0.0, 30.0])
    assert (c.low, c.high) == (0.0, 30.0) and c.mean - c.std < 0
    assert algo_spread({"a": {"td3": c}}) == {"td3": (0.0, 30.0, "range over seeds")}
    two = algo_spread({"a": {"td3": c}, "b": {"td3": cell([50.0, 70.0])}})
    assert two["td3"] == (10.0, 60.0, "range of the per-task seed means")


def test_a_task_at_two_budgets_counts_once_across_tasks(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    for seed in range(2):
        short = make_run(logs, "td3", "reach_site_features", seed, [(1.0, 125)] * 4, evals=[(500, [1.0])])
        _set_record(short, "reach_site_features", n_timesteps=500)
        long = make_run(
            logs, "td3", "reach_site_features", seed, [(9.0, 125)] * 8, evals=[(1000, [9.0])], exp_id=seed + 3
        )
        _set_record(long, "reach_site_features", n_timesteps=1000)
        duplo = make_run(logs, "td3", "reach_duplo_features", seed, [(5.0, 125)] * 4, evals=[(500, [5.0])])
        _set_record(duplo, "reach_duplo_features", n_timesteps=500)
    grouped = group(load_runs(logs)[0])
    long_row, short_row = "reach_site_features [budget=1000]", "reach_site_features [budget=500]"
    assert sorted(grouped) == ["reach_duplo_features", long_row, short_row]
    means = algo_means(mer_cells(grouped))
    # two tasks, not three: reach_site by its 1000-step row (MER 9), reach_duplo (MER 5)
    assert means["td3"][0] == pytest.approx(7.0) and means["td3"][2] == 2
    finals = final_scores(grouped)
    (agg,) = aggregates(finals)
    assert agg.tasks == ("reach_duplo_features", long_row)
    text = final_markdown(finals, [agg])
    assert f"counts once here, by its row with the largest budget; left out: {short_row} (td3)." in text


@pytest.mark.parametrize("task", ["reach_site_features", "reach_site"])
def test_algos_expected_on_a_task_are_those_with_a_bundled_entry(task: str) -> None:
    from harness.cli.errors import ConfigError
    from harness.config.entries import resolve_hyperparams
    from wrappers import resolve_task

    with_entry = []
    for algo in registry.names():
        try:
            resolve_hyperparams(algo, resolve_task(task), "default")
        except ConfigError:
            continue
        with_entry.append(algo)
    assert algos_for(task) == with_entry


def test_the_same_runs_give_the_same_report_bytes(tmp_path: Path) -> None:
    # The across-task IQM interval is a bootstrap: seeded, so a regenerated report differs
    # from the committed one only where its runs do (and the caller's numpy stream is untouched).
    logs = tmp_path / "logs"
    for seed in range(3):
        for task in ("reach_site_features", "reach_duplo_features"):
            evals = [(200, [float(seed + 1)]), (400, [float(3 * seed + len(task) % 5)])]
            make_run(logs, "sac", task, seed, [(1.0 + seed, 100)] * 4, evals=evals)
            make_run(logs, "td3", task, seed, [(2.0 * seed, 100)] * 4, evals=evals)
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    texts = []
    for out in (tmp_path / "a", tmp_path / "b"):
        build_report(logs, out, baseline_episodes=0, command="python -m harness.report -f logs -o out")
        texts.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert np.array_equal(np.random.get_state()[1], before)
    assert texts[0].keys() == texts[1].keys() and "iqm.csv" in texts[0]
    differing = [name for name in texts[0] if texts[0][name] != texts[1][name]]
    assert not differing, differing


def _finished(folder: Path, when: str) -> None:
    path = next(folder.glob("*/run.yml"))
    record = yaml.safe_load(path.read_text())
    path.write_text(yaml.safe_dump({**record, "finished_at": when}))


def test_one_seed_in_two_run_folders_is_refused_or_the_newer_taken(tmp_path: Path) -> None:
    # rl-zoo users rerun a seed: logs/sac/task_1 and task_2 both seeded 0 are one seed, not two.
    logs = tmp_path / "logs"
    old = make_run(logs, "sac", "reach_site_features", 0, [(1.0, 100)] * 4, evals=[(400, [1.0])], exp_id=1)
    new = make_run(logs, "sac", "reach_site_features", 0, [(5.0, 100)] * 4, evals=[(400, [5.0])], exp_id=2)
    _finished(old, "2026-12-01T00:00:00+00:00")
    _finished(new, "2026-12-02T00:00:00+00:00")
    with pytest.raises(ConfigError, match=r"seed 0: 2 run folders with the same settings .*reach_site_features_1"):
        build_report(logs, tmp_path / "out", baseline_episodes=0)
    path = build_report(logs, tmp_path / "out", baseline_episodes=0, duplicates="newest")
    text = path.read_text()
    assert "(n=1)" in text and "(n=2)" not in text
    assert f"left out: {old}" in text
    with (tmp_path / "out" / "final.csv").open() as handle:
        assert [float(r["final_return"]) for r in csv.DictReader(handle)] == [5.0]


def test_seeds_trained_with_other_hyperparameters_are_never_pooled(tmp_path: Path) -> None:
    # Two sweeps under one -f (DDPG and DDPG with twin critics, same budget and env) pooled as
    # seeds of one cell; the same seed in both was called "the same settings" twice.
    logs = tmp_path / "logs"
    for seed, exp_id, critics in ((0, 1, None), (1, 2, None), (0, 3, 2)):
        run = make_run(logs, "ddpg", "reach_site_features", seed, [(1.0, 100)] * 4, evals=[(400, [1.0])], exp_id=exp_id)
        kwargs = {"net_arch": [8]} | ({"n_critics": critics} if critics else {})
        config = {"n_timesteps": 400 + seed, "policy": "MlpPolicy", "policy_kwargs": kwargs}
        (run / "reach_site_features" / "config.yml").write_text(yaml.safe_dump(config))
    expected = r"reach_site_features/ddpg: its runs were trained with other hyperparameters, policy_kwargs \("
    with pytest.raises(ConfigError, match=expected + r".*n_critics.*report each configuration from its own -f"):
        build_report(logs, tmp_path / "out", baseline_episodes=0)
    shutil.rmtree(run)  # the other configuration gone: the two alike seeds report (budgets aside)
    assert "(n=2)" in build_report(logs, tmp_path / "out", baseline_episodes=0).read_text()


def test_several_folders_report_together_and_a_copy_in_both_counts_once(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    make_run(a, "sac", "reach_site_features", 0, [(1.0, 100)] * 4, evals=[(400, [1.0])])
    make_run(b, "td3", "reach_site_features", 0, [(2.0, 100)] * 4, evals=[(400, [2.0])])
    make_run(b, "td3", "reach_site_features", 1, [(3.0, 100)] * 4, evals=[(400, [3.0])])
    text = build_report([a, b, b], tmp_path / "out", baseline_episodes=0).read_text()  # b twice: read once
    assert "(n=2)" in text and "td3" in text and "sac" in text
    assert report.main(["-f", str(a), "-f", str(b), "-o", str(tmp_path / "cli"), "--baseline-episodes", "0"]) == 0
    # A copy of a run in a second folder is the same seed again: refused.
    import shutil

    shutil.copytree(b / "td3", a / "td3")
    with pytest.raises(ConfigError, match="would count one seed twice"):
        build_report([a, b], tmp_path / "out2", baseline_episodes=0)


def test_missing_algorithms_are_judged_against_the_runs_sweep_file(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    sweep = tmp_path / "two.yml"
    sweep.write_text(yaml.safe_dump({"name": "two", "algos": ["ppo", "sac"], "tasks": ["x"], "seeds": [0]}))
    run = make_run(logs, "sac", "reach_site_features", 0, [(1.0, 100)] * 4, evals=[(400, [1.0])])
    record_path = run / "reach_site_features" / "run.yml"
    record = yaml.safe_load(record_path.read_text())
    record_path.write_text(yaml.safe_dump({**record, "sweep": {"name": "two", "file": str(sweep), "run": "r"}}))
    text = build_report(logs, tmp_path / "out", baseline_episodes=0).read_text()
    assert "reach_site_features: no runs of ppo\n" in text  # the sweep asked for ppo; nothing else


def test_step_ticks_are_short() -> None:
    from harness.report.plots import step_label

    assert [step_label(v) for v in (0, 500, 20_000, 125_000, 1_500_000)] == ["0", "500", "20k", "125k", "1.5M"]


# --------------------------------------------------------------------------- reference curves


def test_the_bundled_drqv2_curve_is_the_references_figures() -> None:
    frames, mean, std, seeds = reference_curves.CURVES[0].band()
    assert seeds == 10 and frames[0] == 0 and frames[-1] == 2_980_000 and np.all(np.diff(frames) == 20_000)
    at = dict(zip(frames.tolist(), mean.tolist(), strict=True))
    # The reference's own means (facebookresearch/drqv2 curves/dmc_reach_duplo.csv).
    for frame, published in ((100_000, 12.5), (200_000, 35.0), (300_000, 87.5), (500_000, 146.3), (1_000_000, 202.3)):
        assert at[frame] == pytest.approx(published, abs=0.06), frame
    assert np.all(std >= 0) and std[frames == 500_000][0] > 0


def _drqv2_run(logs: Path, seed: int, **config_changes: Any) -> Path:
    folder = make_run(logs, "drqv2", "reach_duplo", seed, [(float(seed), 125)] * 8, evals=[(1000, [1.0])])
    config: dict[str, Any] = {"policy": "CnnPolicy", "policy_kwargs": {}}
    for key, value in reference_curves.REFERENCE_SETTINGS.items():
        _, _, inner = key.partition(".")
        if inner:
            config["policy_kwargs"][inner] = value
        else:
            config[key] = value
    config.update(config_changes)
    (folder / "reach_duplo" / "config.yml").write_text(yaml.safe_dump(config))
    record = yaml.safe_load((folder / "reach_duplo" / "run.yml").read_text())
    record["env"].update(reference_curves.REFERENCE_ENV)
    (folder / "reach_duplo" / "run.yml").write_text(yaml.safe_dump(record))
    return folder


def test_the_reference_band_is_drawn_only_beside_runs_at_the_references_settings(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    _drqv2_run(logs, 0)
    _drqv2_run(logs, 1, learning_rate=1.0e-4)  # the same value, written differently
    path = build_report(logs, tmp_path / "out", baseline_episodes=0)
    text = path.read_text()
    assert "DrQ-v2 reference (evaluation return" in text and "MIT" in text and "not drawn" not in text
    grouped = group(load_runs(logs)[0])
    assert list(reference_curves.reference_bands(grouped)[0]) == ["reach_duplo"]
    # One run at another learning rate is another experiment: never pooled with these seeds.
    _drqv2_run(logs, 2, learning_rate=3.0e-4)
    with pytest.raises(ConfigError, match=r"reach_duplo/drqv2: its runs were trained with other hyperparameters"):
        group(load_runs(logs)[0])
    # Runs all at another learning rate: no band, and the report says which setting differs.
    other = tmp_path / "other"
    for seed in (0, 1):
        _drqv2_run(other, seed, learning_rate=3.0e-4)
    bands, notes = reference_curves.reference_bands(group(load_runs(other)[0]))
    assert bands == {} and notes == [
        "reach_duplo: DrQ-v2 reference (evaluation return, mean and std of 10 seeds) not drawn: the runs differ "
        "from it in learning_rate=0.0003 (reference 0.0001)"
    ]
    # Another action repeat splits the row (never pooled); the split row says why it has no band.
    folder = _drqv2_run(logs, 3)
    _set_record(folder, "reach_duplo", action_repeat=4)
    (logs / "drqv2" / "reach_duplo_3").rename(tmp_path / "set_aside")  # seed 2, the other learning rate
    notes = reference_curves.reference_bands(group(load_runs(logs)[0]))[1]
    assert any("action_repeat=4 (reference 2)" in n for n in notes)
    # No DrQ-v2 on reach_duplo: nothing to say.
    assert reference_curves.reference_bands({"reach_site": {}}) == ({}, [])
