# quadfmu front door. `make paper` runs the main job, `make test` every test, `make bench` the
# benchmarks. Everything a fresh machine needs is set up by these targets.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
CARGO_TARGET_DIR ?= target
export CARGO_TARGET_DIR

.PHONY: paper docs test test-rust test-python bench fmus test-fmus lib model-descriptions venv \
	clean native-metrics test-c test-wine deps campaign tuning

## The paper's scenarios through the FMUs with fmpy (`quadfmu paper`: Tables 1-2, convergence,
## printed limits, out/metrics.json, figures out/fig*.png), cross-checked number by number
## against the native run in out/native; then Tables 1-2 under rule N (docs/baselines.md) at
## the points of the tuning campaign (campaigns/tuning.toml, run afresh into
## out/campaigns/tuning), out/rule-n.txt; then the masters table, out/masters.md.
paper: fmus lib venv
	mkdir -p out/native
	@echo "+ native run: cargo run --release --bin paper -- out/native (log: out/native/paper.log)"
	cargo run --release --bin paper -- out/native > out/native/paper.log
	rm -rf out/campaigns/tuning
	$(VENV)/bin/quadfmu campaign campaigns/tuning.toml --out out/campaigns/tuning
	$(VENV)/bin/quadfmu paper out --native out/native/metrics.json --tuning out/campaigns/tuning

## docs/fmus.md, generated from the checked-in modelDescription/*.xml.
docs: venv
	$(VENV)/bin/quadfmu docs modelDescription docs/fmus.md

## Regenerates the checked-in modelDescription/*.xml and *.html from the Rust variable tables
## (`make fmus` only checks them, and stops if they are stale).
model-descriptions:
	cargo run --release --bin gen_model_description

## Every test: formatting, lints, Rust unit and integration tests, Python tests on the FMUs.
## The win64 binaries are required here (the Windows run needs them).
test: PACKAGE_FLAGS = --require-win64
test: deps fmus test-rust test-python test-c test-wine

test-rust:
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo test --all-targets
	cargo test --doc

## The Python tests (tests/python) on the FMUs, the test FMU and the library, against the
## native run of `make native-metrics`.
test-python: fmus test-fmus lib native-metrics venv
	QUADFMU_NATIVE=$(QF_OUT)/native $(VPY) -m pytest -q tests/python

## C API (src/capi, include/quadfmu.h): examples/c/closed_loop.c built with -Werror against
## the library of `make lib`, run, and its figures compared with the native run (1e-9 rel.).
QF_OUT = $(abspath $(CARGO_TARGET_DIR))
native-metrics:
	mkdir -p $(QF_OUT)/native
	cargo run --release --bin paper -- $(QF_OUT)/native > $(QF_OUT)/native/paper.log

test-c: lib native-metrics
	mkdir -p $(QF_OUT)/c
	gcc -std=c11 -O2 -Wall -Wextra -Werror -Iinclude -Iexamples/c examples/c/closed_loop.c \
	  -L$(QF_OUT)/release -Wl,-rpath,$(QF_OUT)/release -lquadfmu -lm -o $(QF_OUT)/c/closed_loop
	$(QF_OUT)/c/closed_loop > $(QF_OUT)/c/closed_loop.json
	$(PYTHON) examples/c/compare_metrics.py $(QF_OUT)/native/metrics.json \
	  $(QF_OUT)/c/closed_loop.json --label "C API (examples/c/closed_loop.c)"

## Windows: DLL exports/imports of every FMU, then examples/wine/master.c (an FMI master in C)
## cross-compiled with mingw-w64 and run under Wine on the win64 DLLs (skips if Wine is absent).
test-wine: fmus native-metrics
	$(PYTHON) tests/wine/run.py --native $(QF_OUT)/native/metrics.json --out $(QF_OUT)/wine

bench: fmus test-fmus lib venv
	cargo bench --bench closed_loop
	$(VPY) bench/compare.py
	$(VPY) bench/fmpy_overhead.py
	$(VPY) bench/campaign.py --json $(QF_OUT)/bench/campaign.json

## The shipped robustness campaign (campaigns/default.toml: 1,998 cases, native runner) on an
## embedded Dask LocalCluster sized to the machine: the Parquet dataset in
## out/campaigns/default, its report in docs/robustness.md (figures in docs/robustness/).
## The folder is made afresh: a campaign folder refuses a rerun by another build (a rebuilt
## library), so that its rows never mix two builds. (`quadfmu campaign` itself resumes.)
campaign: lib venv
	rm -rf out/campaigns/default
	time $(VENV)/bin/quadfmu campaign campaigns/default.toml --out out/campaigns/default
	$(VENV)/bin/quadfmu campaign report out/campaigns/default --out docs/robustness.md

## The tuning sweep of rule N (docs/baselines.md) as a campaign (campaigns/tuning.toml), then
## its analysis: the section "Rule N applied" of docs/baselines.md and its Pareto fronts.
tuning: lib venv
	rm -rf out/campaigns/tuning
	time $(VENV)/bin/quadfmu campaign campaigns/tuning.toml --out out/campaigns/tuning
	$(VENV)/bin/quadfmu campaign tuning out/campaigns/tuning --doc docs/baselines.md

## Debian packages and rustup pieces a fresh machine may lack (build/install-deps.sh).
deps:
	bash build/install-deps.sh

## .venv: the pinned requirements.txt, then this package editable (`pip install -e .`: the
## `quadfmu` command; it uses the repository's target/release and dist/).
venv: deps $(VENV)/.installed
# bench/requirements.txt: benchmark-only dependencies (numba), needed by `make bench` and by
# tests/python/test_ports.py, not at run time.
$(VENV)/.installed: requirements.txt bench/requirements.txt pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q -r requirements.txt -r bench/requirements.txt
	$(VPY) -m pip install -q -e .
	touch $@

## The product FMUs under dist/ (build/package.py; it checks that modelDescription/ is current).
## The linux64 binaries are built for glibc 2.17 with the venv's cargo-zigbuild (ziglang).
ZIGBUILD = --zigbuild $(VENV)/bin/cargo-zigbuild
fmus: deps venv
	$(PYTHON) build/package.py $(PACKAGE_FLAGS) $(ZIGBUILD)

## The test FMU Passthrough under $(CARGO_TARGET_DIR)/test-fmus (never in dist/): for
## tests/python and bench/fmpy_overhead.py.
test-fmus: deps venv
	$(PYTHON) build/package.py --test-models --out $(QF_OUT)/test-fmus $(ZIGBUILD)

## The C API library $(CARGO_TARGET_DIR)/release/libquadfmu.so (include/quadfmu.h), which the
## Python package calls for every summary and report.
lib:
	cargo build --release --lib

clean:
	cargo clean
	rm -rf dist out $(VENV)
