# The two commands: `make demo` and `make test` (each sets everything up first).
VENV   ?= .venv
PY     := $(VENV)/bin/python
CARGO  ?= cargo
TAKEOFF := target/release/examples/takeoff

.PHONY: demo test venv build lint rust-test py-test study clean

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

lint: venv
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	$(PY) -m ruff check scripts tests python benchmarks

rust-test:
	$(CARGO) test --workspace --exclude wise-py

py-test: build
	WISE_TAKEOFF_BIN=$(TAKEOFF) $(PY) -m pytest

## test: lint, every Rust test, every Python test
test: lint rust-test py-test

## study: the step-size convergence study quoted in the README
study:
	$(CARGO) run --release -p wise-core --example step_study

clean:
	rm -rf $(VENV) target
