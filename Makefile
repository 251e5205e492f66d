# The two commands: `make demo` and `make test` (each sets everything up first).
VENV   ?= .venv
PY     := $(VENV)/bin/python
CARGO  ?= cargo
TAKEOFF := target/release/examples/takeoff

.PHONY: demo test venv build lint rust-test py-test study train scores clean

$(VENV)/.stamp: requirements-dev.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements-dev.txt
	touch $@

venv: $(VENV)/.stamp

build: venv
	$(CARGO) build --release -p wise-core --examples
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --release --quiet

## demo: the paper's scripted take-off with both hydro methods, side by side
demo: build
	$(PY) scripts/compare_takeoff.py --binary $(TAKEOFF)
	$(PY) -m wise_gym takeoff --hydro planing
	$(PY) -m wise_gym.benchmark --no-progress --episodes 32 --task WiSE-GroundEffect-v0 \
		--controller pid --controller models/WiSE-GroundEffect-v0/model.zip
	$(PY) -m wise_gym.benchmark --no-progress --episodes 32 --task WiSE-TakeOff-v0 \
		--controller pid --controller models/WiSE-TakeOff-v0/model.zip

lint: venv
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	$(PY) -m ruff check scripts tests python benchmarks training
	$(PY) -m ruff format --check scripts tests python benchmarks training

rust-test:
	$(CARGO) test --workspace --exclude wise-py

py-test: build
	WISE_TAKEOFF_BIN=$(TAKEOFF) $(PY) -m pytest

## test: lint, every Rust test, every Python test
test: lint rust-test py-test

## train: the shipped policies (see the README for wall times)
train: build
	$(PY) training/train.py --task WiSE-GroundEffect-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-GroundEffect-v0
	$(PY) training/train.py --task WiSE-TakeOff-v0 --algo ppo --config training/configs/ppo.yml \
		--out models/WiSE-TakeOff-v0

## scores: the README's harness table (256 episodes, seeds 10000+)
scores: build
	$(PY) scripts/score_table.py --episodes 256 --markdown benchmarks/scores.md

## study: the step-size convergence study quoted in the README
study:
	$(CARGO) run --release -p wise-core --example step_study

clean:
	rm -rf $(VENV) target
