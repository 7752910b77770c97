# make demo: set up and run the paper's example end to end into out/
# make test: set up and run the whole test suite (what CI runs)
# make bench: measure mtdra against omega and Slugs (set SLUGS to the slugs executable) into
#   out/bench; pass options with BENCH_ARGS, e.g. make bench BENCH_ARGS="--sizes 16,32"
PYTHON ?= python3
VENV ?= .venv
BIN = $(VENV)/bin
BENCH_ARGS ?=
STAMP = $(VENV)/.installed

.PHONY: demo test lint typecheck unit bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/mtdra demo --out out

lint: $(STAMP)
	$(BIN)/ruff check mtdra verify exporters tests grammar bench

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(BIN)/pytest -q

test: lint typecheck unit

bench: $(STAMP)
	$(BIN)/python -m bench $(BENCH_ARGS)

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
