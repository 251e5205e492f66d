"""Env-steps per second on the episode mix, side by side in one run.

The workload is what users run: each task flown by the PID baseline from reset to the end of its
episode (the take-off: the float at rest, the hump, planing, the rotation and the climb; ground
effect: the flight), every craft of the batch in its own episode, ended craft reset on the next
step. The PID's actions are recorded once, closed loop, then every contender replays them from
the same seeds, so all of them fly exactly the same episodes and only the stepping is timed:

- ``WiseVectorEnv`` (one binding call per step for the whole batch), 1 and 2 threads, with the
  SIMD kernel (the default: calm craft of the file four at a time, in flight and on the water) and with
  every craft on the scalar reference path (``TaskBatch.set_kernel(False)``), side by side, and
  with the kernel's derivative in single precision (``precision="f32"``: eight craft a call, the
  state and the integration in f64);
- the pure-Rust task batch on the same actions (``cargo run --release --example task_replay``,
  no Python in the loop), 1 and 2 threads: stepping only, and writing each step's outputs into
  flat buffers in the step's pass (``--outputs``), the work ``WiseVectorEnv.step`` asks of the
  core, so that the ratio to it is the Python layer's cost;
- Gymnasium's ``CartPoleVectorEnv`` and EnvPool's ``CartPole-v1`` (2 threads, ``pip install
  envpool``; left out with a note when it is not installed), at the same N;
- one ``gym.make`` env (the wrappers included) against ``Simulator.step`` at N = 1 on the same
  episode (the same states and commands);
- stable-baselines3's ``WiseVecEnv`` (what ``training/train.py`` steps, its per-craft infos built
  lazily) against ``WiseVectorEnv`` on the same episodes, 2 threads, at N = 256 (the training
  batch of the configs) and at N.

Every contender is run once per repeat, in turn, and the table gives medians over repeats; a
ratio is the median over repeats of the ratio within each, its two sides timed one after the
other (``PAIRED_ORDER``), so that the host's drift between repeats (these machines are shared)
does not enter it.

    python benchmarks/bench_envs.py [--num-envs 4096] [--repeats 3] [--tasks takeoff_v1,ground_effect]
        [--markdown FILE] [--json FILE] [--binary target/release/examples/task_replay]
"""

from __future__ import annotations

import os

# The PID's matrix products must leave no BLAS thread spinning beside the timed stepping.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import wise_gym  # noqa: E402
from wise_gym.controllers import make_controller  # noqa: E402
from wise_gym.envs import TASKS, WiseVectorEnv  # noqa: E402
from wise_gym.sb3 import WiseVecEnv  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
#: The registered id of each task file, for the single-env rows.
TASK_IDS = {name: task_id for task_id, name in TASKS.items()}
CARTPOLE_STEPS = 500
#: The order in which each repeat times a task's contenders (side, threads): the two sides of
#: each ratio the targets name next to each other (pure Rust writing the outputs, the Python
#: layer on one thread, then on two, pure Rust on two), then the others.
PAIRED_ORDER = [
    ("rust_outputs", 1),
    ("python", 1),
    ("python", 2),
    ("rust_outputs", 2),
    ("rust", 1),
    ("rust", 2),
    ("scalar", 1),
    ("scalar", 2),
    ("f32", 1),
    ("f32", 2),
]


def record(task: str, n: int) -> np.ndarray:
    """The PID's actions (T, n, 2) float32 over the task's longest episode, closed loop from
    seeds 0 .. n - 1, ended craft reset on the next step (the env's default)."""
    env = WiseVectorEnv(num_envs=n, task=task)
    ctl = make_controller("pid", task, n)
    obs, _ = env.reset(seed=0)
    steps = env._batch.max_episode_steps
    actions = np.empty((steps, n, 2), dtype=np.float32)
    for k in range(steps):
        actions[k] = ctl(obs)
        obs, _, terminated, truncated, _ = env.step(actions[k])
        done = terminated | truncated
        if done.any():
            ctl.reset(done)
    env.close()
    return actions


def time_env(env: WiseVectorEnv, actions: np.ndarray) -> float:
    """Seconds to step ``env`` through ``actions`` from the seeds of the recording."""
    env.reset(seed=0)
    t0 = time.perf_counter()
    for a in actions:
        env.step(a)
    return time.perf_counter() - t0


def time_sb3(env: WiseVecEnv, actions: np.ndarray) -> float:
    """Seconds to step the SB3 ``env`` through ``actions`` from the seeds of the recording (craft i
    from seed i, as ``WiseVectorEnv.reset(seed=0)``)."""
    env.seed(0)
    env.reset()
    t0 = time.perf_counter()
    for a in actions:
        env.step(a)
    return time.perf_counter() - t0


def time_rust(binary: Path, task: str, path: Path, n: int, threads: int, outputs: bool) -> float:
    """Seconds for the pure-Rust task batch to step through the actions in ``path``, writing the
    steps' outputs into buffers when ``outputs``."""
    cmd = [str(binary), "--task", task, "--num-envs", str(n), "--threads", str(threads)]
    cmd += ["--actions", str(path), "--repeats", "1"] + (["--outputs"] if outputs else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return float(json.loads(out)["median_s"])


def cartpole_contenders(n: int) -> dict[str, gym.vector.VectorEnv]:
    """Gymnasium's CartPoleVectorEnv and, when installed, EnvPool's CartPole-v1 on 2 threads."""
    envs: dict[str, gym.vector.VectorEnv] = {
        "Gymnasium CartPoleVectorEnv": gym.make_vec(
            "CartPole-v1", num_envs=n, vectorization_mode="vector_entry_point"
        )
    }
    try:
        import envpool
    except ImportError:
        print("EnvPool is not installed (pip install envpool): its row is left out", file=sys.stderr)
    else:
        envs["EnvPool CartPole-v1 (2 threads)"] = envpool.make_gymnasium(
            "CartPole-v1", num_envs=n, batch_size=n, num_threads=2, seed=0
        )
    return envs


def time_cartpole(name: str, env: gym.vector.VectorEnv, actions: np.ndarray) -> float:
    # EnvPool takes its seed when it is made; Gymnasium's at the reset.
    env.reset() if name.startswith("EnvPool") else env.reset(seed=0)
    t0 = time.perf_counter()
    for a in actions:
        env.step(a)
    return time.perf_counter() - t0


def single_env_rows(task: str, repeats: int) -> tuple[float, float, float]:
    """(µs per ``gym.make`` env step, µs per ``Simulator.step`` at N = 1, the median of their ratio
    within each repeat) on one PID episode."""
    actions = record(task, 1)[:, 0]
    env = gym.make(TASK_IDS[task])
    obs, _ = env.reset(seed=0)
    start = env.unwrapped.state
    # The recorded episode's length: replay up to its end, where a single env stops.
    length = len(actions)
    for k, a in enumerate(actions):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            length = k + 1
            break
    actions = actions[:length]
    commands = wise_gym._core.action_to_command(actions.astype(np.float64))
    sim = wise_gym.Simulator(num_craft=1, num_threads=1)
    env_times, sim_times = [], []
    for _ in range(repeats):
        env.reset(seed=0)
        t0 = time.perf_counter()
        for a in actions:
            env.step(a)
        env_times.append(time.perf_counter() - t0)
        sim.reset(state=start[None, :])
        rows = [c[None, :] for c in commands]
        t0 = time.perf_counter()
        for c in rows:
            sim.step(c)
        sim_times.append(time.perf_counter() - t0)
    env.close()
    ratio = statistics.median(e / s for e, s in zip(env_times, sim_times, strict=True))
    return statistics.median(env_times) / length * 1e6, statistics.median(sim_times) / length * 1e6, ratio


#: The batch the training configs step (``n_envs`` in ``training/configs/ppo.yml``).
SB3_TRAINING_ENVS = 256


def sb3_rows(task: str, sizes: list[int], repeats: int) -> dict[int, tuple[float, float, float]]:
    """{N: (WiseVectorEnv env-steps/s, WiseVecEnv env-steps/s, the median of their ratio within
    each repeat)} on the PID's episodes at each N, 2 threads, the two timed in turn each repeat."""
    out = {}
    for size in sizes:
        actions = record(task, size)
        gym_env = WiseVectorEnv(num_envs=size, task=task, num_threads=2)
        sb3_env = WiseVecEnv(TASK_IDS[task], num_envs=size, num_threads=2)
        gym_times, sb3_times = [], []
        for _ in range(repeats):
            gym_times.append(time_env(gym_env, actions))
            sb3_times.append(time_sb3(sb3_env, actions))
        steps = len(actions) * size
        ratio = statistics.median(g / b for g, b in zip(gym_times, sb3_times, strict=True))
        out[size] = (steps / statistics.median(gym_times), steps / statistics.median(sb3_times), ratio)
        gym_env.close()
        sb3_env.close()
    return out


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--num-envs", type=int, default=4096)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tasks", default="takeoff_v1,ground_effect")
    parser.add_argument("--binary", type=Path, default=ROOT / "target/release/examples/task_replay")
    parser.add_argument("--markdown", type=Path)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    if not args.binary.exists():
        parser.error(f"--binary: {args.binary} not found (cargo build --release --example task_replay)")
    n, repeats = args.num_envs, args.repeats
    tasks = args.tasks.split(",")
    results: dict[str, Any] = {"num_envs": n, "repeats": repeats, "tasks": {}}
    rng = np.random.default_rng(0)
    poles = cartpole_contenders(n)
    pole_actions = rng.integers(0, 2, size=(CARTPOLE_STEPS, n)).astype(np.int32)
    pole_times: dict[str, list[float]] = {k: [] for k in poles}
    with tempfile.TemporaryDirectory() as tmp:
        recorded = {}
        for task in tasks:
            recorded[task] = record(task, n)
            recorded[task].tofile(Path(tmp) / f"{task}.f32")
        envs = {(t, k): WiseVectorEnv(num_envs=n, task=t, num_threads=k) for t in tasks for k in (1, 2)}
        scalar_envs = {key: WiseVectorEnv(num_envs=n, task=key[0], num_threads=key[1]) for key in envs}
        f32_envs = {
            key: WiseVectorEnv(num_envs=n, task=key[0], num_threads=key[1], precision="f32") for key in envs
        }
        for env in scalar_envs.values():
            env._batch.set_kernel(False)
        kernel_isa = next(iter(envs.values()))._batch.kernel
        times: dict[tuple[str, str, int], list[float]] = {}

        def timed(task: str, side: str, threads: int) -> float:
            path = Path(tmp) / f"{task}.f32"
            if side == "python":
                return time_env(envs[(task, threads)], recorded[task])
            if side == "scalar":
                return time_env(scalar_envs[(task, threads)], recorded[task])
            if side == "f32":
                return time_env(f32_envs[(task, threads)], recorded[task])
            return time_rust(args.binary, task, path, n, threads, outputs=side == "rust_outputs")

        for _ in range(repeats):
            for task in tasks:
                # The two sides of each ratio one after the other: the host's speed drifts over
                # seconds, and a ratio is taken within each repeat (`ratio` below).
                for side, threads in PAIRED_ORDER:
                    times.setdefault((task, side, threads), []).append(timed(task, side, threads))
            for name, env in poles.items():
                pole_times[name].append(time_cartpole(name, env, pole_actions))
    single = {task: single_env_rows(task, repeats) for task in tasks}
    sb3 = {task: sb3_rows(task, sorted({SB3_TRAINING_ENVS, n}), repeats) for task in tasks}
    results["kernel"] = kernel_isa

    def rate(task: str, side: str, threads: int) -> float:
        return len(recorded[task]) * n / statistics.median(times[(task, side, threads)])

    def ratio(task: str, a: tuple[str, int], b: tuple[str, int]) -> float:
        """Rate of ``a`` over rate of ``b``: the median over repeats of the ratio within each."""
        ta, tb = times[(task, *a)], times[(task, *b)]
        return statistics.median(y / x for x, y in zip(ta, tb, strict=True))

    pole_rates = {k: CARTPOLE_STEPS * n / statistics.median(v) for k, v in pole_times.items()}
    lines = [
        f"Episode mix (the PID from reset to each episode's end), N = {n}, env-steps per second, "
        f"medians of {repeats} repeats; SIMD kernel on {kernel_isa}, and the scalar path "
        '(`set_kernel(False)`) and the kernel in single precision (`precision="f32"`) in the same run:',
        "",
        "| task | threads | WiseVectorEnv | WiseVectorEnv, scalar path | kernel / scalar | pure Rust, "
        "step only | pure Rust, outputs written | WiseVectorEnv / Rust (outputs written) "
        "| 2 threads / 1 (Python) "
        + "".join(f"| WiseVectorEnv / {k} " for k in pole_rates)
        + "| WiseVectorEnv, f32 | f32 / f64 "
        + "".join(f"| f32 / {k} " for k in pole_rates)
        + "|",
        "|---|---|---|---|---|---|---|---|---|---|---|" + "---|" * (2 * len(pole_rates)),
    ]
    for task in tasks:
        results["tasks"][task] = {"steps": len(recorded[task])}
        for threads in (1, 2):
            py, rs = rate(task, "python", threads), rate(task, "rust", threads)
            ro = rate(task, "rust_outputs", threads)
            sc = rate(task, "scalar", threads)
            kernel_gain = ratio(task, ("python", threads), ("scalar", threads))
            layer = ratio(task, ("python", threads), ("rust_outputs", threads))
            scaling = ratio(task, ("python", 2), ("python", 1))
            cells = [TASK_IDS[task], str(threads), f"{py:,.0f}", f"{sc:,.0f}", f"{kernel_gain:.2f}"]
            cells += [f"{rs:,.0f}", f"{ro:,.0f}", f"{layer:.3f}", f"{scaling:.2f}" if threads == 2 else ""]
            cells += [f"{py / r:.2f}" if threads == 2 else "" for r in pole_rates.values()]
            f32 = rate(task, "f32", threads)
            cells += [f"{f32:,.0f}", f"{ratio(task, ('f32', threads), ('python', threads)):.2f}"]
            cells += [f"{f32 / r:.2f}" if threads == 2 else "" for r in pole_rates.values()]
            lines.append("| " + " | ".join(cells) + " |")
            results["tasks"][task][f"threads_{threads}"] = {
                "python": py,
                "python_f32": f32,
                "python_scalar": sc,
                "rust": rs,
                "rust_outputs": ro,
                "python_over_rust_outputs": layer,
            }
            if threads == 2:
                results["tasks"][task]["two_threads_over_one"] = scaling
    lines += ["", f"CartPole at N = {n} (random actions), env-steps per second:", ""]
    lines += ["| env | env-steps/s |", "|---|---|"]
    lines += [f"| {k} | {v:,.0f} |" for k, v in pole_rates.items()]
    results["cartpole"] = pole_rates
    lines += [
        "",
        "One environment (`gym.make`, its wrappers included) against `Simulator.step` at N = 1 on the "
        "same episode, µs per step:",
        "",
        "| task | gym.make env step (µs) | Simulator.step, N = 1 (µs) | env / Simulator |",
        "|---|---|---|---|",
    ]
    for task, (env_us, sim_us, env_over_sim) in single.items():
        lines.append(f"| {TASK_IDS[task]} | {env_us:.2f} | {sim_us:.2f} | {env_over_sim:.2f} |")
        results["tasks"][task]["single_env_us"] = env_us
        results["tasks"][task]["simulator_n1_us"] = sim_us
    lines += [
        "",
        "stable-baselines3's `WiseVecEnv` (what `training/train.py` steps) against `WiseVectorEnv` "
        "on the same episodes, 2 threads, env-steps per second:",
        "",
        "| task | N | WiseVectorEnv | WiseVecEnv (SB3) | WiseVecEnv / WiseVectorEnv |",
        "|---|---|---|---|---|",
    ]
    for task, by_n in sb3.items():
        for size, (gym_rate, sb3_rate, sb3_over_gym) in by_n.items():
            cells = [TASK_IDS[task], str(size), f"{gym_rate:,.0f}", f"{sb3_rate:,.0f}"]
            lines.append("| " + " | ".join(cells + [f"{sb3_over_gym:.2f}"]) + " |")
            results["tasks"][task][f"sb3_n{size}"] = {"gymnasium": gym_rate, "sb3": sb3_rate}
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    sys.exit(main())
