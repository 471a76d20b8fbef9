# Two commands set everything up on a fresh machine: `make run` and `make test`.
# Each creates .venv/ when missing and re-installs only when pyproject.toml changed,
# with one stamp per extra so that `make run` then `make test` still installs pytest.
# `make test PYTHON=python3.12` builds and uses its own .venv-python3.12/, and
# `make test QT=6.8.0` pins PySide6-Essentials in a .venv-qt6.8.0/ of its own, so the
# interpreters and Qt versions CI tries never share (or clobber) an environment.
PYTHON ?= python3
QT ?=
VENV ?= .venv$(if $(filter-out python3,$(notdir $(PYTHON))),-$(notdir $(PYTHON)))$(if $(QT),-qt$(QT))
QT_PIN := $(if $(QT),'PySide6-Essentials==$(QT)')
PY := $(VENV)/bin/python

.PHONY: run lint test test-fast bench docs clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(VENV)/.stamp-run: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[plot]' $(QT_PIN)
	touch $@

$(VENV)/.stamp-test: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,plot]' $(QT_PIN)
	touch $@

run: $(VENV)/.stamp-run
	$(PY) main.py $(ARGS)

# ruff over the whole tree and mypy over durer_core/ and app/ (both pinned in the test
# extra, configured in pyproject.toml)
lint: $(VENV)/.stamp-test
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

# lint first: CI runs `make test`, so it checks the style too
test: lint
	QT_QPA_PLATFORM=offscreen $(PY) -m pytest $(PYTEST_ARGS)

# the quick loop while working: no lint, and the tests marked slow left out
test-fast: $(VENV)/.stamp-test
	QT_QPA_PLATFORM=offscreen $(PY) -m pytest -m "not slow" $(PYTEST_ARGS)

$(VENV)/.stamp-bench: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,bench]' $(QT_PIN)
	touch $@

bench: $(VENV)/.stamp-bench
	$(PY) bench/run.py $(ARGS)

$(VENV)/.stamp-docs: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[docs]' $(QT_PIN)
	touch $@

# the site, in docs/_build/html; every warning is an error, all of them reported at once;
# -E reads every page afresh, so a warning of one run is reported again by the next.
# The example notebook is executed on the way (its outputs are made here, never committed).
docs: $(VENV)/.stamp-docs
	QT_QPA_PLATFORM=offscreen $(PY) -m sphinx -b html -E -W --keep-going -q docs docs/_build/html

clean:
	rm -rf .venv .venv-* .pytest_cache .hypothesis .mypy_cache docs/_build
