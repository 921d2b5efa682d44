# The README's two commands: `make run` and `make test`. Both work on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PORT ?= 8000
CHROMIUM := /usr/bin/chromium
PG_INITDB := /usr/lib/postgresql/15/bin/initdb

.PHONY: run test install install-test chromium postgres bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --upgrade --quiet pip

$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(VENV)/.installed $@

install: $(VENV)/.installed

install-test: $(VENV)/.installed-test

# Playwright cannot download its own browser here: the tests use Debian's Chromium.
chromium:
	@if [ ! -x $(CHROMIUM) ]; then \
	  if [ "$$(id -u)" != 0 ]; then \
	    echo "make test: $(CHROMIUM) is missing and installing it needs root: run 'sudo apt-get install -y chromium'" >&2; exit 1; \
	  fi; \
	  echo "make test: installing Debian's chromium for the browser tests"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	fi

# The database tests run on SQLite and on a throwaway PostgreSQL 15 cluster the suite starts itself.
postgres:
	@if [ ! -x $(PG_INITDB) ]; then \
	  if [ "$$(id -u)" != 0 ]; then \
	    echo "make test: PostgreSQL 15 is missing and installing it needs root: run 'sudo apt-get install -y postgresql'" >&2; exit 1; \
	  fi; \
	  echo "make test: installing Debian's postgresql for the database tests"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null; \
	fi

run: install
	PORT=$(PORT) $(BIN)/teamstudy serve

test: install-test chromium postgres
	$(BIN)/python -m pytest $(PYTEST_ARGS)

bench: install-test
	$(BIN)/teamstudy bench

clean:
	rm -rf $(VENV) .pytest_cache
