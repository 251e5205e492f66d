"""The standard benchmark suite (wise_gym.suite, ``python -m wise_gym.benchmark --suite``) and user
controllers by dotted path (wise_gym.controllers.plugin): frozen suite definitions, identical tables
between runs and thread counts, and a user's controller scored in one command."""

from __future__ import annotations

import csv
import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wise_gym._core import TASK_IDS
from wise_gym.benchmark import episode_rows, evaluate
from wise_gym.controllers.plugin import find_plugin, is_plugin_spec
from wise_gym.suite import SuiteChanged, available_suites, load_suite, run_suite, task_fingerprint

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent

#: The digest of standard-v1 as released: editing the file or any of its tasks changes it, and must
#: come with a new suite version (standard-v2.toml), never an edit of this number.
STANDARD_V1_DIGEST = "b56c8d4c1bb1262d"


def test_standard_v1_is_frozen_and_covers_every_registered_task():
    suite = load_suite("standard-v1")
    assert "standard-v1" in available_suites()
    suite.check()  # every task is the one the suite was frozen with
    assert suite.digest == STANDARD_V1_DIGEST
    assert {t.id for t in suite.tasks} == set(TASK_IDS)
    for t in suite.tasks:
        assert {"pid", "lqr", "mppi"} <= set(t.controllers), t.id
        for c in t.controllers:
            if c.endswith(".zip"):
                assert (ROOT / c).is_file(), c
        rough = "Rough" in t.id or "Landing" in t.id
        assert t.sea_states == ((0, 1, 2, 3) if rough else (None,)), t.id


def test_a_changed_task_or_definition_changes_the_suite():
    suite = load_suite("standard-v1")
    first = suite.tasks[0]
    edited = dataclasses.replace(
        suite, tasks=(dataclasses.replace(first, fingerprint="0" * 64), *suite.tasks[1:])
    )
    with pytest.raises(SuiteChanged, match=first.id):
        edited.check()
    with pytest.raises(SuiteChanged, match="new suite version"):
        run_suite(edited, episodes=1)
    assert dataclasses.replace(suite, seed=suite.seed + 1).digest != suite.digest
    assert dataclasses.replace(suite, episodes=suite.episodes + 1).digest != suite.digest
    # The fingerprint follows the task's content: two different tasks never share one.
    prints = {task_fingerprint(t.id) for t in suite.tasks}
    assert len(prints) == len(suite.tasks)


def test_bad_suites_and_arguments_are_refused_by_name(tmp_path):
    with pytest.raises(ValueError, match="no suite 'standard-v0'"):
        load_suite("standard-v0")
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'name = "x"\nseed = 1\nepisodes = 0\n[[tasks]]\nid = "WiSE-GroundEffect-v0"\ncontrollers = ["pid"]\n'
    )
    with pytest.raises(ValueError, match="episodes must be a positive integer"):
        load_suite(bad)
    bad.write_text(
        'name = "x"\nseed = 1\nepisodes = 2\n[[tasks]]\nid = "WiSE-Nothing-v0"\ncontrollers = ["pid"]\n'
    )
    with pytest.raises(ValueError, match="not a registered task"):
        load_suite(bad)
    with pytest.raises(ValueError, match="tasks:"):
        run_suite("standard-v1", tasks=["WiSE-Nothing-v0"], episodes=1)
    with pytest.raises(FileNotFoundError, match="no model"):
        run_suite("standard-v1", tasks=["WiSE-GroundEffect-v0"], episodes=1, root=tmp_path)


def _table(result) -> list[dict[str, str]]:
    """A run's table with every value exact (repr round-trips a float) and NaN equal to NaN."""
    return [{k: repr(v) for k, v in row.items()} for row in result.csv_rows()]


def _reduced(num_threads: int):
    # The suite's own cells (every task, sea state and controller, the shipped policies included)
    # on its first two seeds; MPPI, which costs about 1-4 s per simulated second of one craft, is
    # left to its own test below.
    suite = load_suite("standard-v1")
    tasks = tuple(
        dataclasses.replace(t, controllers=tuple(c for c in t.controllers if c != "mppi"))
        for t in suite.tasks
    )
    return run_suite(dataclasses.replace(suite, tasks=tasks), episodes=2, root=ROOT, num_threads=num_threads)


@pytest.fixture(scope="module")
def reduced_runs():
    # Two separate runs, on 2 threads and on 1.
    return _reduced(2), _reduced(1)


def test_the_suite_table_is_identical_between_runs_and_thread_counts(reduced_runs, tmp_path):
    first, one_thread = reduced_runs
    suite = load_suite("standard-v1")
    expected_cells = sum((len(t.controllers) - 1) * len(t.sea_states) for t in suite.tasks)
    assert len(first.scores) == expected_cells
    assert not first.failures
    assert first.leaderboard() == one_thread.leaderboard()
    assert _table(first) == _table(one_thread)
    for cell, rows in first.rows.items():
        for key, value in rows.items():
            np.testing.assert_array_equal(value, one_thread.rows[cell][key], err_msg=f"{cell} {key}")
    assert "REDUCED" in first.leaderboard()  # a reduced run is never mistaken for the suite
    paths = first.write(tmp_path)
    names = {p.name for p in paths}
    assert names == {"leaderboard.md", "scores.csv", "episodes.csv", "sea_state.png", "returns.png"}
    with (tmp_path / "episodes.csv").open() as f:
        assert sum(1 for _ in csv.DictReader(f)) == 2 * expected_cells


def test_the_suite_mppi_cell_is_identical_on_one_and_two_threads():
    runs = [
        run_suite(
            "standard-v1", controllers=["mppi"], tasks=["WiSE-GroundEffect-v0"], episodes=1, num_threads=n
        )
        for n in (1, 2)
    ]
    assert _table(runs[0]) == _table(runs[1])
    assert runs[0].scores[0].score.success_rate == 1.0  # MPPI flies the calm ground-effect task


def test_the_suite_scores_what_the_harness_scores(reduced_runs):
    first = reduced_runs[0]
    for c in first.scores:
        if c.cell.task == "WiSE-GroundEffect-v0" and c.cell.controller == "pid":
            assert repr(c.score) == repr(
                evaluate("WiSE-GroundEffect-v0", "pid", 2, load_suite("standard-v1").seed)
            )
            break
    else:
        pytest.fail("no pid cell on WiSE-GroundEffect-v0")


def test_user_controllers_resolve_by_dotted_path_and_errors_name_the_argument():
    assert is_plugin_spec("user_controllers:WrappedPID")
    assert is_plugin_spec("user_controllers.full_throttle")
    assert not is_plugin_spec("pid")
    assert not is_plugin_spec("models/WiSE-GroundEffect-v0/model.zip")
    assert find_plugin("user_controllers:WrappedPID").__name__ == "WrappedPID"
    with pytest.raises(ValueError, match="cannot import 'no_such_module'"):
        find_plugin("no_such_module:Thing")
    with pytest.raises(ValueError, match="has no attribute 'Missing'"):
        find_plugin("user_controllers:Missing")
    with pytest.raises(ValueError, match="not a class or a function"):
        find_plugin("user_controllers:NOT_CALLABLE")


def test_a_user_controller_class_scores_exactly_as_what_it_flies():
    mine = evaluate("WiSE-GroundEffect-v0", "user_controllers:WrappedPID", 4)
    pid = evaluate("WiSE-GroundEffect-v0", "pid", 4)
    assert repr(dataclasses.replace(mine, controller="pid")) == repr(pid)


def test_a_model_based_user_controller_gets_the_environment():
    rows = episode_rows("WiSE-GroundEffect-v0", "user_controllers:SnapshotHold", 3)
    policy = episode_rows("WiSE-GroundEffect-v0", "user_controllers.full_throttle", 3)
    # Snapshot and restore between steps change nothing: the same episodes as the plain policy.
    for key in ("return", "length", "reason"):
        np.testing.assert_array_equal(rows[key], policy[key])


def test_a_user_controller_is_scored_on_the_suite_in_one_command(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")])}
    out = tmp_path / "mine"
    cmd = [
        sys.executable,
        "-m",
        "wise_gym.benchmark",
        "--suite",
        "standard-v1",
        "--controller",
        "user_controllers:WrappedPID",
        "--task",
        "WiSE-GroundEffect-v0",
        "--task",
        "WiSE-Landing-v0",
        "--episodes",
        "2",
        "--no-progress",
        "--out",
        str(out),
    ]
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert "user_controllers:WrappedPID" in done.stdout
    with (out / "scores.csv").open() as f:
        table = list(csv.DictReader(f))
    assert [(r["task"], r["sea_state"]) for r in table] == [
        ("WiSE-GroundEffect-v0", ""),
        *(("WiSE-Landing-v0", str(k)) for k in range(4)),
    ]
    bad = subprocess.run(
        [*cmd[:5], "--seed", "3"], cwd=ROOT, env=env, capture_output=True, text=True, check=False
    )
    assert bad.returncode == 2 and "--seed: a suite fixes it" in bad.stderr
