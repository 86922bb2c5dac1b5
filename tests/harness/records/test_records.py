"""What runs and studies keep on disk: records name no local path, YAML reads fail in one line."""

from __future__ import annotations

from pathlib import Path

import pytest

from harness.cli.errors import ConfigError
from harness.records import run_record
from harness.records.optuna_storage import open_storage, redacted_url

ROOT = Path(__file__).resolve().parents[3]


def test_a_bundled_hyperparameter_file_is_named_as_in_a_wheel(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # named from the project's root, not from where the command runs
    assert run_record.project_path(ROOT / "hyperparams" / "default" / "sac.yml") == "hyperparams/default/sac.yml"
    assert run_record.project_path(ROOT / "benchmarks" / "sweeps" / "cpu_features.yml") == (
        "benchmarks/sweeps/cpu_features.yml"
    )


def test_a_file_outside_the_project_is_relative_to_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.yml").write_text("{}\n")
    assert run_record.project_path(tmp_path / "mine.yml") == "mine.yml"
    assert not run_record.project_path(tmp_path / "mine.yml").startswith("/")


def test_a_run_in_a_checkout_records_its_commit() -> None:
    # After harness/ grew folders, REPO_ROOT pointed at harness/ and every record said commit: null.
    assert run_record.REPO_ROOT == ROOT
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout (an exported source tree)")
    state = run_record.git_state()
    assert isinstance(state["commit"], str) and len(state["commit"]) == 40, state
    assert isinstance(state["dirty"], bool)


def test_records_round_trip_and_leave_no_temporary_file(tmp_path: Path) -> None:
    path = tmp_path / "run.yml"
    run_record.write_yaml(path, {"seed": 3, "budget": {"n_timesteps": 1000}})
    assert run_record.read_mapping(path) == {"seed": 3, "budget": {"n_timesteps": 1000}}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.yml"]


def test_bad_records_are_one_line_errors(tmp_path: Path) -> None:
    assert run_record.read_mapping(tmp_path / "missing.yml", missing_ok=True) == {}
    with pytest.raises(ConfigError, match="cannot read"):
        run_record.read_mapping(tmp_path / "missing.yml")
    (tmp_path / "list.yml").write_text("- a\n- b\n")
    with pytest.raises(ConfigError, match="does not hold a mapping"):
        run_record.read_mapping(tmp_path / "list.yml")
    (tmp_path / "torn.yml").write_text("a: [1, 2\n")
    with pytest.raises(ConfigError, match="cannot read") as raised:
        run_record.read_mapping(tmp_path / "torn.yml")
    assert "\n" not in str(raised.value)


def test_a_storage_url_is_shown_without_its_password() -> None:
    assert redacted_url("postgresql://me:secret@db/optuna") == "postgresql://me:***@db/optuna"
    assert redacted_url("not a url") == "not a url"


def test_a_study_storage_is_created_only_when_asked(tmp_path: Path) -> None:
    with pytest.raises(ConfigError):
        open_storage(f"sqlite:///{tmp_path / 'none.db'}", create=False)
    assert not (tmp_path / "none.db").exists()
    open_storage(f"sqlite:///{tmp_path / 'new.db'}")
    assert (tmp_path / "new.db").is_file()


def test_the_cpu_is_named_with_its_generation(tmp_path: Path) -> None:
    """Two VMs both called "AMD EPYC" differ 2x in speed; the family/model numbers tell them apart."""
    block = (
        "processor\t: {n}\nvendor_id\t: AuthenticAMD\ncpu family\t: {family}\n"
        "model\t\t: {model}\nmodel name\t: AMD EPYC\nstepping\t: 2\n"
    )
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text(block.format(n=0, family=23, model=1) + "\n" + block.format(n=1, family=25, model=17) + "\n")
    assert run_record.cpu_model(cpuinfo) == "AMD EPYC"
    assert run_record.cpu_identity(cpuinfo) == "family 23 model 1 stepping 2"  # the first processor's
    assert run_record.cpu_identity(tmp_path / "absent") is None
