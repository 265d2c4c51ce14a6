# `make run` and `make test` do all set-up themselves: a fresh clone needs only python3 and make.
SHELL := /bin/bash
VENV  := .venv
BIN   := $(VENV)/bin
STAMP := $(VENV)/.installed
# Third-party-style example plugins (plugins/README.md), installed like anyone's plugin would be.
EXAMPLES := plugins/examples/nlmanip_parser_keyword plugins/examples/nlmanip_spatial_box

.PHONY: setup run test lint bench clean

setup:
	@sh scripts/setup-system.sh
	@$(MAKE) --no-print-directory $(STAMP)
	@$(BIN)/nlmanip setup

# Reinstall only when the project's or an example plugin's dependencies change.
$(STAMP): pyproject.toml $(EXAMPLES:%=%/pyproject.toml)
	@test -x $(BIN)/python || python3 -m venv $(VENV)
	@$(BIN)/python -m pip install --quiet --disable-pip-version-check --upgrade pip
	@$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[dev,ray]'
	@for example in $(EXAMPLES); do \
		$(BIN)/python -m pip install --quiet --disable-pip-version-check -e $$example || exit 1; \
	done
	@touch $@

run: setup
	@$(BIN)/nlmanip

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

test: lint
	$(BIN)/pytest

# The runs report first; the target checks (pytest benchmarks) come last and fail the target
# when a median misses its target by more than the machine's noise.
bench: setup
	$(BIN)/nlmanip bench --layouts 50
	$(BIN)/nlmanip bench --physics --layouts 6 --stages planning
	$(BIN)/nlmanip bench --device-sweep
	NLMANIP_SOAK=1 NLMANIP_SOAK_RUNS=100 NLMANIP_SOAK_PLANS=16 $(BIN)/pytest -q -s -m soak tests/resources/test_memory_soak.py
	$(BIN)/pytest benchmarks -s --benchmark-columns=min,median,max,rounds --benchmark-sort=name

clean:
	rm -rf $(VENV) .cache .pytest_cache .mypy_cache .ruff_cache
