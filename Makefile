# quadfmu front door. `make paper` runs the main job, `make test` every test, `make bench` the
# benchmarks. Everything a fresh machine needs is set up by these targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
CARGO_TARGET_DIR ?= target
export CARGO_TARGET_DIR

.PHONY: paper test test-rust test-python bench fmus venv clean

## The paper's scenario: native run (Tables 1-2, convergence, printed limits, out/metrics.json).
paper: fmus
	cargo run --release --bin paper -- out

## Every test: formatting, lints, Rust unit and integration tests, Python tests on the FMUs.
test: test-rust test-python

test-rust:
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo test --all-targets

test-python: fmus venv
	$(VPY) -m pytest -q tests/python

bench:
	cargo bench --bench closed_loop

venv: $(VENV)/.installed
$(VENV)/.installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q -r requirements.txt
	touch $@

## FMUs under dist/ (built by build/package.py).
fmus:
	$(PYTHON) build/package.py

clean:
	cargo clean
	rm -rf dist out $(VENV)
