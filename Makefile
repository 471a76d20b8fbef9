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

.PHONY: run lint test bench clean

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

# ruff (pinned in the test extra, configured in pyproject.toml) over the whole tree
lint: $(VENV)/.stamp-test
	$(VENV)/bin/ruff check .

# lint first: CI runs `make test`, so it checks the style too
test: lint
	QT_QPA_PLATFORM=offscreen $(PY) -m pytest $(PYTEST_ARGS)

$(VENV)/.stamp-bench: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,bench]' $(QT_PIN)
	touch $@

bench: $(VENV)/.stamp-bench
	$(PY) bench/run.py $(ARGS)

clean:
	rm -rf .venv .venv-* .pytest_cache .hypothesis
