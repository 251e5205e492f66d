"""The harness on Ray (wise_gym.distributed): the same rows and the same table as the local run
whatever the chunking, a worker killed mid-sweep retried and counted once, what cannot be
recovered reported. One local Ray cluster of 2 CPUs serves the module."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

# The cluster's processes talk over the loopback interface only (read when Ray is imported, and
# inherited by its workers and by the second driver below).
os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
ray = pytest.importorskip("ray")
pq = pytest.importorskip("pyarrow.parquet")

from ray import cloudpickle  # noqa: E402

from wise_gym import distributed  # noqa: E402
from wise_gym.benchmark import evaluate, main, sweep  # noqa: E402
from wise_gym.controllers import make_controller  # noqa: E402
from wise_gym.errors import InvalidArgumentError  # noqa: E402

# The factories below are defined here, a module the workers cannot import: send them by value.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

TASK = "WiSE-GroundEffectRough-v0"
EPISODES = 12


@pytest.fixture(scope="module")
def cluster():
    """A local Ray cluster of 2 CPUs for the whole module; its address for a second driver."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


@pytest.fixture(scope="module")
def local():
    """The local harness on the grid the tests sweep: pid and lqr at sea states 1 and 3."""
    return sweep([TASK], ["pid", "lqr"], EPISODES, sea_states=[1, 3])


def same_rows(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    """Every column equal, bit for bit (NaN where the other has NaN)."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)


def same_score(a, b) -> bool:
    ra, rb = a.row(), b.row()
    return ra.keys() == rb.keys() and all(
        ra[k] == rb[k] or (isinstance(ra[k], float) and np.isnan(ra[k]) and np.isnan(rb[k])) for k in ra
    )


@pytest.mark.parametrize(
    ("chunk_size", "cpus_per_task"),
    [(5, 1), (EPISODES, 1), (3, 2)],
    ids=["chunks-of-5-on-2-workers", "one-chunk-per-cell", "chunks-of-3-one-worker-2-threads"],
)
def test_a_sweep_on_ray_is_the_local_run_row_by_row(
    cluster, local, tmp_path: Path, chunk_size: int, cpus_per_task: int
) -> None:
    out = tmp_path / "rows.csv"
    result = distributed.sweep(
        [TASK],
        ["pid", "lqr"],
        EPISODES,
        sea_states=[1, 3],
        chunk_size=chunk_size,
        cpus_per_task=cpus_per_task,
        out=out,
        progress=False,
    )
    assert result.failures == []
    assert list(result.rows) == list(local.rows)
    for cell, rows in local.rows.items():
        assert same_rows(result.rows[cell], rows), cell
        assert list(rows["episode"]) == list(range(EPISODES))
    for a, b in zip(result.scores, local.scores, strict=True):
        assert a.cell == b.cell and same_score(a.score, b.score)
    assert result.table() == local.table()
    # The rows file is the local one, byte for byte.
    mine = tmp_path / "local.csv"
    sweep([TASK], ["pid", "lqr"], EPISODES, sea_states=[1, 3], out=mine)
    assert out.read_bytes() == mine.read_bytes()
    with out.open() as f:
        lines = list(csv.DictReader(f))
    assert len(lines) == 4 * EPISODES
    assert {(r["controller"], r["sea_state"]) for r in lines} == {
        (c, k) for c in ("pid", "lqr") for k in ("1", "3")
    }


def test_benchmark_gives_the_scores_of_evaluate(cluster, tmp_path: Path) -> None:
    scores = distributed.benchmark("WiSE-GroundEffect-v0", ["pid", "lqr"], 10, seed=321, chunk_size=4)
    for name, s in zip(["pid", "lqr"], scores, strict=True):
        assert same_score(s, evaluate("WiSE-GroundEffect-v0", name, 10, seed=321))
    # Parquet rows: one per episode, the cell's columns first.
    out = tmp_path / "rows.parquet"
    distributed.sweep(["WiSE-GroundEffect-v0"], ["pid"], 10, seed=321, chunk_size=4, out=out, progress=False)
    table = pq.read_table(out)
    assert table.num_rows == 10
    assert table.column_names[:3] == ["task", "controller", "episode"]
    assert table.column("seed").to_pylist() == list(range(321, 331))


class KillOnce:
    """A PID factory whose third call, among all workers, kills its worker process (as a crash or a
    lost node would): every call leaves a file ``call-<n>`` in ``folder``."""

    def __init__(self, folder: Path, task: str, die_at: int = 2) -> None:
        self.folder, self.task, self.die_at = folder, task, die_at

    def __call__(self, num_envs: int):
        n = 0
        while True:
            try:
                os.close(os.open(self.folder / f"call-{n}", os.O_CREAT | os.O_EXCL | os.O_WRONLY))
                break
            except FileExistsError:
                n += 1
        if n == self.die_at:
            os._exit(1)
        return make_controller("pid", "ground_effect_rough", num_envs)


def test_a_worker_killed_mid_sweep_is_retried_and_counted_once(cluster, local, tmp_path: Path) -> None:
    result = distributed.sweep(
        [TASK],
        {"pid": KillOnce(tmp_path, TASK)},
        EPISODES,
        sea_states=[1, 3],
        chunk_size=4,
        max_retries=2,
        progress=False,
    )
    # Six chunks, one killed and run again: seven calls, and no failure left.
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"call-{n}" for n in range(7)]
    assert result.failures == []
    for cell in result.rows:
        rows = result.rows[cell]
        assert list(rows["episode"]) == list(range(EPISODES))  # complete, none twice
        assert same_rows(rows, local.rows[cell])
    assert [s.cell for s in result.scores] == [s.cell for s in local.scores if s.cell.controller == "pid"]
    for s in result.scores:
        assert same_score(s.score, next(t.score for t in local.scores if t.cell == s.cell))


class AlwaysDies:
    def __call__(self, num_envs: int):
        os._exit(1)


class Raises:
    def __call__(self, num_envs: int):
        raise ValueError("this controller cannot be built")


def test_what_cannot_be_recovered_is_reported(cluster, local, tmp_path: Path) -> None:
    out = tmp_path / "rows.csv"
    controllers = {"pid": "pid", "dies": AlwaysDies(), "raises": Raises()}
    result = distributed.sweep(
        [TASK], controllers, EPISODES, sea_states=[1], chunk_size=6, max_retries=1, out=out, progress=False
    )
    failed = sorted((f["cell"].controller, f["chunk"], f["first"], f["episodes"]) for f in result.failures)
    assert failed == [("dies", 0, 0, 6), ("dies", 1, 6, 6), ("raises", 0, 0, 6), ("raises", 1, 6, 6)]
    errors = {f["cell"].controller: f["error"] for f in result.failures}
    assert "this controller cannot be built" in errors["raises"]
    assert "Worker" in errors["dies"] or "died" in errors["dies"], errors["dies"]
    # The complete cell is scored as the local harness scores it; the failed ones are not scored.
    assert [s.cell.controller for s in result.scores] == ["pid"]
    pid = next(s for s in local.scores if s.cell.controller == "pid" and s.cell.sea_state == 1)
    assert same_score(result.scores[0].score, pid.score)
    assert len(out.read_text().splitlines()) == 1 + EPISODES
    with pytest.raises(RuntimeError, match="raises chunk 0"):
        distributed.benchmark(TASK, {"raises": Raises()}, 4, progress=False)


def test_bad_arguments_are_named(cluster, tmp_path: Path) -> None:
    for kwargs, name in [
        ({"chunk_size": 0}, "chunk_size"),
        ({"cpus_per_task": 0}, "cpus_per_task"),
        ({"max_retries": -1}, "max_retries"),
        ({"out": tmp_path / "rows.txt"}, "rows"),
    ]:
        with pytest.raises(ValueError, match=name):
            distributed.sweep([TASK], ["pid"], 4, progress=False, **kwargs)
    with pytest.raises(ValueError, match="tasks"):
        distributed.sweep(TASK, ["pid"], 4)
    # What every chunk would refuse is refused before any task runs, naming the argument.
    for kwargs, name in [({"seed": -1}, "seed"), ({"seed": 2**64 - 2}, "seed"), ({"sea_states": [9]}, "sea")]:
        with pytest.raises(InvalidArgumentError, match=name):
            distributed.sweep([TASK], ["pid"], 4, progress=False, **kwargs)
    with pytest.raises(ValueError, match="controllers"):
        distributed.sweep([TASK], {"a": "pid", "b": 3}, 4)


def test_the_command_line_on_an_existing_cluster_prints_the_local_table(cluster, tmp_path: Path) -> None:
    argv = ["--task", TASK, "--controller", "pid", "--sea-state", "2", "--episodes", "6", "--no-progress"]
    main([*argv, "--markdown", str(tmp_path / "local.md")])
    # A second driver, as a user's shell would run it, sent to this module's cluster by address.
    remote = [*argv, "--markdown", str(tmp_path / "ray.md"), "--ray", cluster, "--chunk-size", "4"]
    done = subprocess.run(
        [sys.executable, "-m", "wise_gym.benchmark", *remote], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "ray.md").read_text() == (tmp_path / "local.md").read_text()
    assert "| 2 | pid |" in done.stdout
