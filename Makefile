# The two commands: `make demo` and `make test` (each sets everything up first).
VENV   ?= .venv
PY     := $(VENV)/bin/python
CARGO  ?= cargo
TAKEOFF := target/release/examples/takeoff

.PHONY: demo test venv build lint rust-test py-test study bench suite train scores clean

$(VENV)/.stamp: requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements-dev.txt
	touch $@

venv: $(VENV)/.stamp

## build: the core's examples, then the abi3 wheel (one for every Python >= 3.10) into dist/,
## installed into the venv: the tests run against the wheel a user gets.
build: venv
	$(CARGO) build --release -p wise-core --examples
	rm -rf dist
	$(VENV)/bin/maturin build --release --quiet --out dist
	$(PY) -m pip install --quiet --force-reinstall --no-deps dist/*.whl

## demo: the paper's scripted take-off with both hydro methods, side by side
demo: build
	$(PY) scripts/compare_takeoff.py --binary $(TAKEOFF)
	$(PY) -m wise_gym takeoff --hydro planing
	$(PY) -m wise_gym.benchmark --no-progress --episodes 32 --task WiSE-GroundEffect-v0 \
		--controller pid --controller models/WiSE-GroundEffect-v0/model.zip
	$(PY) -m wise_gym.benchmark --no-progress --episodes 32 --task WiSE-TakeOff-v1 \
		--controller pid --controller models/WiSE-TakeOff-v1/model.zip

lint: build
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	$(PY) -m ruff check scripts tests python benchmarks training
	$(PY) -m ruff format --check scripts tests python benchmarks training
	cd /tmp && $(abspath $(PY)) -m mypy.stubtest wise_gym._core --ignore-missing-stub

rust-test:
	$(CARGO) test --workspace --exclude wise-py

py-test: build
	WISE_TAKEOFF_BIN=$(TAKEOFF) $(PY) -m pytest

## test: lint (with stubtest of wise_gym._core), every Rust test, every Python test
test: lint rust-test py-test

## train: the shipped policies (see the README for wall times)
train: build
	$(PY) training/train.py --task WiSE-GroundEffect-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-GroundEffect-v0
	$(PY) training/train.py --task WiSE-TakeOff-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-TakeOff-v0
	$(PY) training/train.py --task WiSE-TakeOff-v1 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-TakeOff-v1 --torch-threads 1
	$(PY) training/train.py --task WiSE-GroundEffectRough-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-GroundEffectRough-v0 --torch-threads 1
	$(PY) training/train.py --task WiSE-Landing-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-Landing-v0 --torch-threads 1
	$(PY) training/train.py --task WiSE-TakeOffRough-v0 --algo ppo --config training/configs/takeoff_rough_stage1.yml \
		--out runs/takeoff-rough-stage1 --seed 3 --threads 1 --torch-threads 1 --no-progress
	$(PY) training/train.py --task WiSE-TakeOffRough-v0 --algo ppo --config training/configs/takeoff_rough_stage2.yml \
		--out models/WiSE-TakeOffRough-v0 --seed 4 --threads 1 --torch-threads 1 --no-progress

## scores: the README's harness table (256 episodes, seeds 10000+), then the learning results over
## five training seeds (IQM with 95 % stratified-bootstrap intervals; runs kept in runs/multiseed*);
## the take-off v1's curriculum as five trials of two runs, the better on validation kept (ten seeds)
scores: build
	$(PY) scripts/score_table.py --episodes 256 --markdown benchmarks/scores.md
	$(PY) scripts/multiseed.py --task WiSE-GroundEffect-v0 --config training/configs/ppo.yml \
		--markdown benchmarks/multiseed_ground_effect.md --json benchmarks/multiseed_ground_effect.json --retrain
	$(PY) scripts/multiseed.py --task WiSE-TakeOff-v0 --config training/configs/ppo.yml \
		--markdown benchmarks/multiseed_takeoff.md --json benchmarks/multiseed_takeoff.json --retrain
	$(PY) scripts/multiseed.py --task WiSE-TakeOff-v1 --config training/configs/curriculum_v1.yml \
		--runs runs/multiseed-curriculum --population 2 \
		--markdown benchmarks/multiseed_takeoff_v1.md --json benchmarks/multiseed_takeoff_v1.json --retrain
	$(PY) scripts/multiseed.py --task WiSE-TakeOff-v1 --config training/configs/ppo.yml \
		--markdown benchmarks/multiseed_takeoff_v1_plain.md --json benchmarks/multiseed_takeoff_v1_plain.json --retrain

## bench: the README's throughput figures on the episode mix (EnvPool installed beside, for the
## comparison), then where the thread pool starts to pay; about 10 minutes on 2 cores
bench: build
	$(PY) -m pip install --quiet -r requirements-bench.txt
	$(PY) benchmarks/bench_envs.py --markdown benchmarks/envs.md --json benchmarks/envs.json
	$(PY) benchmarks/bench_threshold.py --markdown benchmarks/threshold.md

## suite: the standard benchmark suite, the README's leaderboard (benchmarks/suite/standard-v1; about
## 70 minutes on 2 cores, most of it MPPI)
suite: build
	$(PY) -m wise_gym.benchmark --suite standard-v1 --no-progress --out benchmarks/suite/standard-v1

## study: the step-size convergence study and the single-precision study quoted in the README
study:
	$(CARGO) run --release -p wise-core --example step_study
	$(CARGO) run --release -p wise-core --example precision_study

clean:
	rm -rf $(VENV) target dist
