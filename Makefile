# Two commands set everything up on a fresh machine: `make run` and `make test`.
# Each creates .venv/ when missing and re-installs only when pyproject.toml changed,
# with one stamp per extra so that `make run` then `make test` still installs pytest.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python

.PHONY: run lint test bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(VENV)/.stamp-run: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e .
	touch $@

$(VENV)/.stamp-test: pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

run: $(VENV)/.stamp-run
	$(PY) main.py $(ARGS)

# ruff (pinned in the test extra, configured in pyproject.toml) over the whole tree
lint: $(VENV)/.stamp-test
	$(VENV)/bin/ruff check .

# lint first: CI runs `make test`, so it checks the style too
test: lint
	QT_QPA_PLATFORM=offscreen $(PY) -m pytest $(PYTEST_ARGS)

bench: $(VENV)/.stamp-test
	$(PY) bench/run.py

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
