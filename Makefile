# Two commands do all the set-up on a fresh machine:
#   make book   build the executable book into _build/html (warnings are errors)
#   make test   create or update .venv and run every test (unit tests + nbval + browser)
# and five more to read and re-run it:
#   make serve      serve _build/html on 127.0.0.1 (the embedded 3D viewer needs HTTP)
#   make lab        JupyterLab on 127.0.0.1 with the live rerun viewer, offline
#   make reproduce  execute every notebook; figures (PNG + SVG) and the scorecard CSV
#   make pdf        the whole book as one PDF (_build/pdf/parachute.pdf), offline
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
MATHJAX_DIR := _build/.mathjax
WEBVIEWER_DIR := _build/.rerun-web/rerun
JOBS   ?= 2
PORT   ?= 8000
UNIT_IGNORE := --ignore=tests/test_browser_book.py --ignore=tests/test_browser_lab.py
LAB_PORT ?= 8888
REPRODUCE_DIR ?= _build/reproduce
# static runs (book, nbval): notebooks write recordings but do not open a live viewer
export PARACHUTE_STATIC := 1
# a study recomputed here (its committed record stale, parachute.io.cache) goes to _build, never
# over a tracked file
export PARACHUTE_CACHE_DIR ?= $(CURDIR)/_build/cache

.PHONY: venv test test-fast test-portability test-browser book book-full book-clean pdf webviewer serve lab reproduce bench clean

$(STAMP): pyproject.toml requirements-lock.txt
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-lock.txt
	$(PY) -m pip install -q --no-deps -e .
	@echo "make venv: compiling the fast path once (numba; about 20 s on 2 cores)"
	$(PY) -c "from parachute.integrate import fast; fast.warm()"
	touch $(STAMP)

venv: $(STAMP)

## unit, property, CLI and acceptance tests, every notebook under nbval, then the browser tier
## (unit tests run in a random order, pytest-randomly, which prints its seed at the top;
## --randomly-seed=N replays one order; a notebook's cells run in order)
test: venv
	$(PY) -m pytest -n $(JOBS) tests $(UNIT_IGNORE)
# nbval on one worker: two xdist workers starting their Jupyter kernels at once can draw the same
# TCP port (a fresh-clone run lost 12_two_body.ipynb to "Kernel died before replying")
	$(PY) -m pytest -p no:randomly --nbval-lax notebooks
	$(MAKE) --no-print-directory test-browser

## real headless Chromium (Debian's chromium, driven by Playwright): the built book's
## embedded viewers (builds the book first) and the live JupyterLab path.  Skipped, with
## a message, when Chromium is missing (.ci/run installs it).
test-browser: venv
	@if $(PY) -c "import sys; sys.path.insert(0, 'tools'); import browser; sys.exit(0 if browser.chromium() else 1)"; then \
	  $(MAKE) --no-print-directory book && \
	  PARACHUTE_BROWSER_REQUIRED=1 $(PY) -m pytest tests/test_browser_book.py tests/test_browser_lab.py; \
	else \
	  echo "make test: SKIPPING the browser tier: no Chromium (apt-get install -y chromium, or set CHROMIUM=/path)"; \
	fi

## the fast tier only (no slow simulations, no notebooks)
test-fast: venv
	$(PY) -m pytest -m "not slow" tests $(UNIT_IGNORE)

## the fast tier under settings that change floating-point rounding, as another CPU,
## libm or numba would: unoptimized numba, numba's fastmath (FMA contraction,
## reassociation; tests/_bounds.py says why the tolerances hold), and numba switched off
## (pure Python; the tests marked `compiled_speed` need compiled speed and are left out
## there; unoptimized numba cannot cache the integrator, so the tests marked `needs_cache`
## are left out of that run).  Each setting compiles into its own cache (numba's cache ignores the flags), warmed
## first as `make venv` warms the default one, and named by an absolute path (tests run the CLI
## in temporary folders).
test-portability: venv
	NUMBA_OPT=0 NUMBA_CACHE_DIR=$(CURDIR)/_build/.numba-opt0 $(PY) -c "from parachute.integrate import fast; fast.warm()"
	NUMBA_OPT=0 NUMBA_CACHE_DIR=$(CURDIR)/_build/.numba-opt0 $(PY) -m pytest -n $(JOBS) -m "not slow and not needs_cache" -q tests $(UNIT_IGNORE)
	PARACHUTE_NUMBA_FASTMATH=1 NUMBA_CACHE_DIR=$(CURDIR)/_build/.numba-fastmath $(PY) -c "from parachute.integrate import fast; fast.warm()"
	PARACHUTE_NUMBA_FASTMATH=1 NUMBA_CACHE_DIR=$(CURDIR)/_build/.numba-fastmath $(PY) -m pytest -n $(JOBS) -m "not slow" -q tests $(UNIT_IGNORE)
	NUMBA_DISABLE_JIT=1 $(PY) -m pytest -n $(JOBS) -m "not slow and not compiled_speed" -q tests $(UNIT_IGNORE)

$(MATHJAX_DIR)/mathjax/tex-chtml.js:
	mkdir -p $(MATHJAX_DIR)
	cd $(MATHJAX_DIR) && npm install --silent --no-audit --no-fund --no-save --prefix . mathjax@3 >/dev/null
	mkdir -p $(MATHJAX_DIR)/mathjax && cp -r $(MATHJAX_DIR)/node_modules/mathjax/es5/. $(MATHJAX_DIR)/mathjax/
	rm -rf $(MATHJAX_DIR)/node_modules $(MATHJAX_DIR)/package.json $(MATHJAX_DIR)/package-lock.json

## rerun's web viewer, extracted from the installed rerun-sdk (skipped when up to date)
webviewer: venv
	$(PY) tools/extract_webviewer.py $(WEBVIEWER_DIR)

## build the book; notebooks re-execute only when changed (jupyter-cache)
book: venv $(MATHJAX_DIR)/mathjax/tex-chtml.js webviewer
	$(VENV)/bin/jupyter-book build . --builder html -W -n --keep-going

## the whole book as one PDF, offline: one HTML page (notebooks from the execution cache) printed
## by headless Chromium (tools/pdf.py); no LaTeX needed
pdf: venv $(MATHJAX_DIR)/mathjax/tex-chtml.js webviewer
	$(VENV)/bin/jupyter-book build . --builder singlehtml -W -n --keep-going
	$(PY) tools/pdf.py --html _build/singlehtml --out _build/pdf/parachute.pdf --min-pages 300

## serve the built book on 127.0.0.1 (browsers refuse the viewer's wasm from file://)
serve:
	@test -f _build/html/index.html || { echo "make serve: no _build/html: run make book first"; exit 2; }
	@echo "Serving the book at http://127.0.0.1:$(PORT)/ (Ctrl-C stops it)"
	@$(PY) -m http.server $(PORT) --bind 127.0.0.1 --directory _build/html

## JupyterLab on 127.0.0.1 with the project's kernel; rerun-notebook's widget served by
## the same server, so the live viewer works offline
lab: venv
	@env -u PARACHUTE_STATIC $(PY) tools/lab.py --port $(LAB_PORT)

## execute every notebook from scratch; figures as PNG + SVG and the scorecard as CSV
reproduce: venv
	$(PY) tools/reproduce.py --out $(REPRODUCE_DIR) --jobs $(JOBS)

## force a full re-execution of every notebook
book-full: book-clean book

book-clean:
	rm -rf _build/html _build/jupyter_execute _build/.jupyter_cache _build/.doctrees

## the speed figures of README's performance table, each as a ratio measured in one run
bench: venv
	$(PY) benchmarks/bench_speed.py
	$(PY) benchmarks/bench_sweeps.py
	$(PY) benchmarks/bench_simulate.py
	$(PY) benchmarks/bench_identify.py
	$(PY) benchmarks/bench_kernels.py
	$(PY) benchmarks/bench_riser.py
	$(PY) benchmarks/bench_commands.py

clean:
	rm -rf _build .pytest_cache .hypothesis
