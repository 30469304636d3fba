# One-command set-up: every target creates .venv with python3 -m venv and
# installs what it needs, so each works on a fresh machine that has only Python.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: reproduce test bench docs clean clean-numba

# pip byte-compiles what it installs one file at a time; compileall does it on every core
# (the imports then read .pyc files even where PYTHONDONTWRITEBYTECODE is set).
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet --no-compile -e '.[test]'
	$(PY) -m compileall -q -j 0 $(VENV)/lib src
	touch $(STAMP)

# The explorer's browser tests drive Debian's chromium (no browser download): installed
# here when missing and we are root; otherwise those tests skip and say why.
CHROMIUM := /usr/bin/chromium
BROWSER  := $(VENV)/.browser

$(BROWSER): $(STAMP)
	@if [ ! -x $(CHROMIUM) ] && [ "$$(id -u)" = 0 ]; then \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium; fi
	@if [ -x $(CHROMIUM) ]; then touch $(BROWSER); else \
	    echo "make: $(CHROMIUM) missing and not root: the browser tests will skip"; fi

# The kernels compiled first (once per machine), so that every later command answers at once
reproduce: $(STAMP)
	$(VENV)/bin/biqs warmup
	$(VENV)/bin/biqs reproduce --out results

test: $(STAMP) $(BROWSER)
	MPLBACKEND=Agg $(PY) -m pytest -n auto

bench: $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,bench]'
	$(PY) benchmarks/run.py

# The documentation site (Sphinx, MyST, numpydoc, sphinx-gallery), the examples of examples/
# run and their figures drawn, warnings as errors: docs/_build/html/index.html
docs: $(STAMP)
	$(PY) -m sphinx -W --keep-going -b html docs docs/_build/html

clean:
	rm -rf $(VENV) results build docs/_build docs/api docs/auto_examples docs/sg_execution_times.rst \
	    src/*.egg-info .pytest_cache .hypothesis

# numba's cached kernels: numba checks a kernel's own source file only, so a kernel that
# compiles in a function of another module keeps running the old code after that module is
# edited. Clear them after editing a compiled module (a fresh install is unaffected).
clean-numba:
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
