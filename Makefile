# make verify  - set up .venv if needed, run the quick verification suite, write reports/
# make test    - set up .venv if needed, run the default (fast) tests
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: setup verify test slow lint benchmark mumps clean
setup:
	@bash scripts/setup_venv.sh

verify: setup
	$(PY) -m lcverify report --out reports --jobs 2

test: setup
	$(PY) -m pytest

slow: setup
	$(PY) -m pytest -m slow

lint: setup
	$(VENV)/bin/ruff check lcverify manufactured reference_solver tests benchmarks

benchmark: setup
	$(PY) -m pytest benchmarks --benchmark-only -o addopts=""

# MUMPS needs Debian's library and headers first (as root).
mumps:
	apt-get install -y libmumps-seq-dev libopenblas0-pthread
	$(PY) -m pip install -e '.[mumps]'

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
