#!/usr/bin/env bash
# The Python package's set-up and tests, skipping what is already there:
#   1. a virtual environment .venv-py at the repository root (python3 -m venv), if missing;
#   2. the pinned maturin, numpy and pytest in it, each only if missing or another version;
#   3. the package built (release, cargo's incremental build) and installed: pip install ./python;
#   4. the `cdpr` command the tests compare against (target/debug/cdpr, or CDPR_BIN), if missing;
#   5. pytest python/tests, whose last line is pytest's summary ("N passed in S s").
# Works on a fresh clone with Rust and Python 3.9+ (python3, or PYTHON=...), as root or not.
# Exits non-zero when a step or a test fails.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
VENV=${CDPR_VENV:-$ROOT/.venv-py}
PYTHON=${PYTHON:-python3}
export PATH="$VENV/bin:$HOME/.cargo/bin:$PATH"
export PIP_DISABLE_PIP_VERSION_CHECK=1

MATURIN_VERSION=1.16.0
NUMPY_VERSION=2.4.6
PYTEST_VERSION=9.2.0

say() { printf 'python: %s\n' "$*"; }

# --- 1. the virtual environment ----------------------------------------------------------
if [ -x "$VENV/bin/python" ]; then
    say "virtual environment $VENV: present ($("$VENV/bin/python" --version))"
else
    if ! "$PYTHON" -c 'import venv, ensurepip' 2>/dev/null; then
        say "$PYTHON cannot make a virtual environment: install Python 3.9+ with venv (Debian:" \
            "apt-get install python3 python3-venv), or give PYTHON=/path/to/python3"
        exit 1
    fi
    say "virtual environment $VENV: creating with $PYTHON -m venv"
    "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"

# --- 2. the pinned tools -----------------------------------------------------------------
installed() { "$PY" -c "import importlib.metadata as m, sys; print(m.version(sys.argv[1]))" "$1" 2>/dev/null || true; }
for spec in "maturin==$MATURIN_VERSION" "numpy==$NUMPY_VERSION" "pytest==$PYTEST_VERSION"; do
    name=${spec%%==*}
    want=${spec##*==}
    have=$(installed "$name")
    if [ "$have" = "$want" ]; then
        say "$name $want: present"
    else
        say "$name $want: installing with pip${have:+ (found $have)}"
        "$PY" -m pip install --quiet "$spec"
    fi
done

# --- 3. the package ----------------------------------------------------------------------
# No build isolation: the build uses the pinned maturin above instead of downloading one.
say "package cdpr: building (release) and installing with pip install ./python"
t0=$(date +%s)
"$PY" -m pip install --quiet --no-build-isolation --force-reinstall --no-deps ./python
say "package cdpr: installed in $(($(date +%s) - t0)) s"

# --- 4. the command the tests compare against --------------------------------------------
if [ -n "${CDPR_BIN:-}" ]; then
    say "command: CDPR_BIN=$CDPR_BIN"
else
    say "command target/debug/cdpr: cargo build --bin cdpr (up to date in seconds after cargo test)"
    cargo build --quiet --bin cdpr
fi

# --- 5. the tests ------------------------------------------------------------------------
# The pytest script, not `python -m pytest`: that would put the working directory on sys.path,
# and from python/ `import cdpr` would find the sources (without the native module).
exec "$VENV/bin/pytest" python/tests -q -p no:cacheprovider
