#!/usr/bin/env bash
# Create or refresh .venv: made when missing, remade when its interpreter no longer runs
# (a moved or new machine), reinstalled when pyproject.toml changed since the last install.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
PYTHON=${PYTHON:-$(command -v python3.11 || command -v python3)}
STAMP="$VENV/.lcverify-installed"
want=$(sha256sum pyproject.toml | cut -d' ' -f1)

if [ -x "$VENV/bin/python" ] && ! "$VENV/bin/python" -c "import sys" >/dev/null 2>&1; then
    echo "setup: $VENV is broken, recreating it"
    rm -rf "$VENV"
fi
if [ ! -x "$VENV/bin/python" ]; then
    echo "setup: creating $VENV with $PYTHON ($("$PYTHON" --version))"
    "$PYTHON" -m venv "$VENV"
fi
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want" ] && "$VENV/bin/python" -c "import lcverify, skfem, hypothesis" >/dev/null 2>&1; then
    exit 0
fi
echo "setup: installing lcverify and its test tools into $VENV"
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet -e '.[test,lint,reference]'
# Fast direct solvers: optional; SciPy's SuperLU is always the fallback.
if "$VENV/bin/python" -m pip install --quiet -e '.[fast]'; then
    echo "setup: PARDISO (pypardiso) installed"
else
    echo "setup: pypardiso did not install here; the direct solves fall back to MUMPS or SuperLU"
fi
if [ -e /usr/include/dmumps_c.h ] || [ -e /usr/include/mumps/dmumps_c.h ]; then
    "$VENV/bin/python" -m pip install --quiet -e '.[mumps]' \
        && echo "setup: MUMPS (python-mumps) installed" \
        || echo "setup: python-mumps did not build; continuing without it"
fi
echo "$want" > "$STAMP"
