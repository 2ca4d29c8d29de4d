# One command builds the book, one runs the tests; both create .venv on first use.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-$(shell cat environment-requirements.txt pyproject.toml | sha256sum | cut -c1-12)

.PHONY: book test lint data rerun benchmark mutation clean

$(STAMP): environment-requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment-requirements.txt
	rm -f $(VENV)/.installed-*
	touch $(STAMP)

book: $(STAMP)  ## build the book into _build/html (notebooks executed, warnings are errors)
	$(BIN)/jupyter-book build . -W -n --keep-going

test: $(STAMP)  ## unit, property, notebook (nbval), papermill and browser tests
	$(BIN)/python -m pytest

lint: $(STAMP)  ## ruff (pinned in environment-requirements.txt)
	$(BIN)/ruff check seadesign tests benchmarks

data: $(STAMP)  ## regenerate the simulated bench data set into data/bench (refuses to overwrite; make data FORCE=--force)
	$(BIN)/python -m seadesign.testbed --out data/bench $(FORCE)

rerun: $(STAMP)  ## rerun every notebook with PARAMS=file.yml into OUT=runs/NAME
	$(BIN)/python -m seadesign.book.runner $(PARAMS) --out $(OUT)

benchmark: $(STAMP)  ## the design core against the old one, the nonlinear solvers, the report (ratios in one run)
	$(BIN)/python benchmarks/bench_core.py
	$(BIN)/python benchmarks/bench_separable.py
	$(BIN)/python benchmarks/bench_design.py

MUTATION_DIR ?= $(or $(TMPDIR),/tmp)/seadesign-mutation
MUTATE ?=
MUTATION_TESTS ?=
MUTATION_CHILDREN ?= 1
mutation: $(STAMP)  ## mutmut over the physics modules in a scratch copy (slow, not CI); MUTATE=, MUTATION_TESTS= narrow it, MUTATION_CHILDREN= (default 1) sets the parallel runs
	$(BIN)/pip install --quiet mutmut==3.8.1
	rm -rf $(MUTATION_DIR) && mkdir -p $(MUTATION_DIR)
	cp -r seadesign tests data pyproject.toml $(MUTATION_DIR)/
	cp mutation/setup.cfg $(MUTATION_DIR)/setup.cfg
	$(abspath $(BIN))/python mutation/only.py $(MUTATION_DIR)/setup.cfg "$(MUTATE)" "$(MUTATION_TESTS)"
	cd $(MUTATION_DIR) && $(abspath $(BIN))/mutmut run --max-children $(MUTATION_CHILDREN)
	cd $(MUTATION_DIR) && $(abspath $(BIN))/mutmut results --all true > results.txt; \
	  $(abspath $(BIN))/python $(CURDIR)/mutation/score.py results.txt

clean:
	rm -rf _build
