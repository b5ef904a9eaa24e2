# Two commands do all the set-up on a fresh machine:
#   make book   build the executable book into _build/html (warnings are errors)
#   make test   create or update .venv and run every test (unit tests + nbval)
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
MATHJAX_DIR := _build/.mathjax
JOBS   ?= 2
# static runs (book, nbval): notebooks write recordings but do not open a live viewer
export PARACHUTE_STATIC := 1

.PHONY: venv test test-fast book book-full book-clean bench clean

$(STAMP): pyproject.toml requirements-lock.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-lock.txt
	$(PY) -m pip install -q --no-deps -e .
	touch $(STAMP)

venv: $(STAMP)

## unit, property, CLI and acceptance tests, then every notebook under nbval
test: venv
	$(PY) -m pytest -n $(JOBS) tests
	$(PY) -m pytest -n $(JOBS) --nbval-lax --dist loadfile notebooks

## the fast tier only (no slow simulations, no notebooks)
test-fast: venv
	$(PY) -m pytest -m "not slow" tests

$(MATHJAX_DIR)/mathjax/tex-chtml.js:
	mkdir -p $(MATHJAX_DIR)
	cd $(MATHJAX_DIR) && npm install --silent --no-audit --no-fund --no-save --prefix . mathjax@3 >/dev/null
	mkdir -p $(MATHJAX_DIR)/mathjax && cp -r $(MATHJAX_DIR)/node_modules/mathjax/es5/. $(MATHJAX_DIR)/mathjax/
	rm -rf $(MATHJAX_DIR)/node_modules $(MATHJAX_DIR)/package.json $(MATHJAX_DIR)/package-lock.json

## build the book; notebooks re-execute only when changed (jupyter-cache)
book: venv $(MATHJAX_DIR)/mathjax/tex-chtml.js
	$(VENV)/bin/jupyter-book build . --builder html -W -n --keep-going

## force a full re-execution of every notebook
book-full: book-clean book

book-clean:
	rm -rf _build/html _build/jupyter_execute _build/.jupyter_cache _build/.doctrees

bench: venv
	$(PY) benchmarks/bench_simulate.py

clean:
	rm -rf _build .pytest_cache .hypothesis
