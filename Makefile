# crilx: `make run` sets up and runs the main job, `make test` sets up and runs the tests.
PY      ?= python3
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
SWEEP   ?= quick
# cril first and cril_vae after tdgr: cril_vae loads the first-task predictor that cril makes (crilx.train.fit_cache)
# once it is made, instead of waiting for it beside cril
METHODS ?= cril,joint,tdgr,cril_vae,dgr,finetune,rehearsal
SEEDS   ?= 0,1,2,3,4
OUT     ?= multirun
ARGS    ?=

.PHONY: help setup system-deps run test test-all smoke sweep record paper-tables ceiling bench lint format clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*##' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  %-14s %s\n", $$1, $$2}'

system-deps:  ## headless rendering: OSMesa (Debian libosmesa6) unless it is already there
	@if ldconfig -p 2>/dev/null | grep -q libOSMesa; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
		echo "installing libosmesa6 for headless rendering"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6 >/dev/null; \
	else echo "headless rendering needs OSMesa: run  sudo apt-get install -y libosmesa6"; exit 1; fi

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	@touch $(STAMP)

setup: system-deps $(STAMP)  ## create .venv and install crilx (editable) with its test tools

run: setup  ## the main job: CRIL on the default (quick) preset
	$(BIN)/crilx +method=cril

test: setup  ## the test suite (CPU, a few minutes)
	$(BIN)/pytest

smoke: setup  ## every method on the smoke preset, two seeds, in parallel
	$(BIN)/crilx +method=$(METHODS) preset=smoke seed=0,1 hydra/launcher=joblib -m

sweep: setup  ## the quick reproduction: seven methods x five seeds, two runs at a time, one core each (rerun resumes); ARGS: overrides for every run
	$(BIN)/crilx seed=$(SEEDS) +method=$(METHODS) preset=$(SWEEP) threads=1 eval.workers=1 progress=false \
		out_root=$(OUT) hydra/launcher=joblib hydra.launcher.n_jobs=2 $(ARGS) -m

record: setup  ## copy finished runs' results.json from $(OUT)/$(SWEEP) into the committed record experiments/$(SWEEP)/runs
	$(BIN)/python -m crilx.report.record $(OUT)/$(SWEEP) experiments/$(SWEEP)/runs

paper-tables: setup  ## rebuild experiments/$(SWEEP)/ (tables, figures) and the README's table from the committed record
	$(BIN)/crilx-report experiments/$(SWEEP)/runs --out experiments/$(SWEEP) --readme README.md

ceiling: setup  ## each of the ten tasks imitated alone, 20 and 100 demonstrations -> experiments/ceiling (rerun resumes)
	$(BIN)/crilx-ceiling --demos 20,100 --table experiments/ceiling task_sequence.limit=null progress=false \
		out_root=$(OUT)

bench: setup  ## throughput figures on this machine -> bench.json
	$(BIN)/python -m crilx.bench --sweep $(OUT)/$(SWEEP)

lint: setup  ## ruff
	$(BIN)/ruff check src tests

format: setup
	$(BIN)/ruff format src tests

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
