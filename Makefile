# make verify  - set up .venv if needed, run the quick verification suite, write reports/
# make test    - set up .venv if needed, run the default (fast) tests
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: setup verify test slow lint benchmark mumps dolfinx test-dolfinx clean
setup:
	@bash scripts/setup_venv.sh

verify: setup
	$(PY) -m lcverify report --out reports --jobs 2

test: setup
	$(PY) -m pytest

slow: setup
	$(PY) -m pytest -m slow

lint: setup
	$(VENV)/bin/ruff check lcverify reference_solver tests benchmarks scripts

benchmark: setup
	$(PY) -m pytest benchmarks --benchmark-only -o addopts=""

# MUMPS needs Debian's library and headers first (as root).
mumps:
	apt-get install -y libmumps-seq-dev libopenblas0-pthread
	$(PY) -m pip install -e '.[mumps]'

# The optional dolfinx backend (Debian's python3-dolfinx, as root) in .venv-dolfinx, and its tests
# serially and under MPI.
dolfinx:
	@bash scripts/setup_dolfinx.sh

test-dolfinx: dolfinx
	.venv-dolfinx/bin/python -m pytest -m dolfinx tests/test_dolfinx_backend.py

clean:
	rm -rf $(VENV) .venv-dolfinx .pytest_cache .hypothesis build *.egg-info
