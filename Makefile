# Set-up is idempotent: the venv is made once; torch 2.13.0 (CPU wheel) goes in before the
# project so that no dependency pulls a CUDA build.
VENV   ?= .venv
PYTHON ?= python3
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: setup run test lint docs bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -e ".[dev]"
	touch $(STAMP)

run: setup
	$(PY) trainers/apt.py

lint: setup
	$(VENV)/bin/ruff check .

test: lint
	$(PY) -m pytest

docs: setup      # the documentation site in site/, strict: a broken link or reference fails
	$(PY) trainers/docs_pages.py check=true
	$(PY) trainers/docs_pages.py
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict -q

bench: setup
	$(PY) benchmarks/update.py

clean:
	rm -rf $(VENV) runs outputs wandb site .pytest_cache .ruff_cache
