# maintplan: two commands for a newcomer, `make demo` and `make test`.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= demo_out

.PHONY: install demo test lint bench schemas grammar paper clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev,urdf]'
	@touch $(STAMP)

install: $(STAMP)

demo: $(STAMP)
	$(BIN)/maintplan --version
	$(BIN)/python -m maintplan_cli.pipeline.demo $(OUT)

lint: $(STAMP)
	$(BIN)/ruff check maintplan_cli tests

test: $(STAMP) lint
	$(BIN)/python -m pytest

bench: $(STAMP)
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
