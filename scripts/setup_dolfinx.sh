#!/usr/bin/env bash
# The optional dolfinx backend: Debian's python3-dolfinx (0.5.2, PETSc with MUMPS, MPI) and a
# virtual environment made from Debian's Python that sees it (--system-site-packages), with the
# suite installed beside it on Debian's numpy (1.24). Needs root for apt-get; skips apt-get when
# dolfinx already imports.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV_DOLFINX:-.venv-dolfinx}
SYSPY=/usr/bin/python3
if ! "$SYSPY" -c "import dolfinx" >/dev/null 2>&1; then
    echo "setup-dolfinx: installing python3-dolfinx and the threaded OpenBLAS (apt-get)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q python3-dolfinx libopenblas0-pthread >/dev/null
fi
if [ ! -x "$VENV/bin/python" ]; then
    "$SYSPY" -m venv --system-site-packages "$VENV"
fi
numpy_version=$("$SYSPY" -c "import numpy; print(numpy.__version__)")
echo "numpy==$numpy_version" > "$VENV/constraints.txt"
"$VENV/bin/python" -m pip install --quiet -c "$VENV/constraints.txt" -e '.[test,reference]'
"$VENV/bin/python" -c "import dolfinx, lcverify; print('setup-dolfinx: dolfinx', dolfinx.__version__, 'with numpy', __import__('numpy').__version__)"
