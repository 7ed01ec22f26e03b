# maintplan: two commands for a newcomer, `make demo` and `make test`.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= demo_out

.PHONY: install demo report-picture test lint bench schemas grammar paper clean corpus

# the install compiles every numba kernel once (maintplan warmup: one family per process, a
# few minutes of CPU on a fresh machine), so no command compiles during a user's planning
$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev,urdf,dask,octomap,ompl,step,corpus]'
	$(BIN)/maintplan warmup
	@touch $(STAMP)

install: $(STAMP)

# the benchmarks' peers (OMPL, OR-Tools, elkai/LKH): only `make bench` needs them
BENCH_STAMP := $(VENV)/.bench-installed
$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -e '.[dev,urdf,dask,octomap,ompl,step,corpus,bench]'
	@touch $(BENCH_STAMP)

# warmup again: a no-op when the kernels are compiled for these sources; after an edit to a
# kernel module (a new cache key) they compile here, not inside the pipeline's planning
demo: $(STAMP)
	$(BIN)/maintplan --version
	$(BIN)/maintplan warmup -q
	$(BIN)/python -m maintplan_cli.pipeline.demo $(OUT)

# ---------------------------------------------------------------- the demo, stage by stage
# The same chain as `maintplan run`, one file target per stage, options from the one config
# (`make -j $(OUT)/program.mpl`; CI batch jobs can ask for any artifact). Each rule runs one
# stage of the config; a stage whose inputs and options are unchanged does no work.
DEMO_CONFIG ?= sample_assemblies/valve/run.yaml
STAGE := $(BIN)/maintplan run $(DEMO_CONFIG) -o $(OUT) --quiet --stage
DEMO_INPUTS := $(DEMO_CONFIG) $(wildcard sample_assemblies/valve/*.yaml sample_assemblies/valve/*.stl)

$(OUT)/relgraph.json: $(STAMP) $(DEMO_INPUTS)
	$(STAGE) relgraph
$(OUT)/mpset.json: $(OUT)/relgraph.json
	$(STAGE) mp-plan
$(OUT)/detections.json: $(OUT)/mpset.json
	$(STAGE) simulate
$(OUT)/beliefs.json: $(OUT)/mpset.json $(OUT)/detections.json
	$(STAGE) fuse
$(OUT)/sequence.json: $(OUT)/mpset.json $(OUT)/beliefs.json
	$(STAGE) sequence
$(OUT)/voxelmap.json: $(STAMP) $(DEMO_INPUTS)
	$(STAGE) voxelize
$(OUT)/asdmap.json: $(OUT)/voxelmap.json
	$(STAGE) asd
$(OUT)/paths.json: $(OUT)/asdmap.json $(OUT)/sequence.json
	$(STAGE) pathplan
$(OUT)/program.mpl: $(OUT)/sequence.json $(OUT)/paths.json
	$(STAGE) compile-dsl
$(OUT)/report.html: $(OUT)/program.mpl
	$(STAGE) report

# the picture beside the valve sample (README): the demo's report, as headless Chromium shows it
report-picture: demo
	$(BIN)/python -m maintplan_cli.pipeline.snapshot $(OUT)/report.html sample_assemblies/valve/report.png 1000 1400

lint: $(STAMP)
	$(BIN)/ruff check maintplan_cli tests

# the kernels compile once, one family per process, before the test workers start: left to
# them, each worker compiled the same planners again (a cold run: 115-120 s of compilation each)
# the STEP corpus (sample_assemblies/cad_corpus): generated with build123d + bd_warehouse,
# not committed; tests and the bench read it from here (and build it when it is missing)
CORPUS := .cache/corpus
$(CORPUS)/.built: $(STAMP) sample_assemblies/cad_corpus/build_corpus.py
	$(BIN)/python sample_assemblies/cad_corpus/build_corpus.py $(CORPUS) --bad
	$(BIN)/python sample_assemblies/cad_corpus/build_corpus.py $(CORPUS) --only flange_joint --screws 25
	@touch $@
corpus: $(CORPUS)/.built

test: $(STAMP) lint corpus
	$(BIN)/maintplan warmup
	$(BIN)/python -m pytest -n auto --durations=15

bench: $(BENCH_STAMP)
	$(BIN)/python -m tests.bench.run

schemas: $(STAMP)
	rm -f schemas/*.json
	$(BIN)/maintplan schema --write-dir schemas

grammar: $(STAMP)
	$(BIN)/python -m maintplan_cli.dsl.regen

paper: $(STAMP)
	$(BIN)/python -m tests.bench.paper

clean:
	rm -rf $(OUT) bench_out .pytest_cache .ruff_cache
