#!/usr/bin/env bash
# Create (idempotently) the Python venv for the CasADi / SymPy peers of pfaff's
# WMR control step, at bench/peers/.venv, and install the pinned requirements.
#
#   bash bench/peers/install.sh          # from anywhere
#   PYTHON=python3.11 bash bench/peers/install.sh
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
req="$here/requirements.txt"
py="${PYTHON:-python3}"

if ! command -v "$py" >/dev/null 2>&1; then
    echo "install.sh: '$py' not found; set PYTHON=/path/to/python3 (>= 3.9)" >&2
    exit 1
fi

if [ ! -x "$venv/bin/python" ]; then
    echo "install.sh: creating venv at $venv"
    "$py" -m venv "$venv"
fi

stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] \
    && "$venv/bin/python" -c 'import casadi, sympy, numpy, pinocchio' >/dev/null 2>&1 \
    && "$venv/bin/python" -m pip show -q cmeel-eigen cmeel-urdfdom-headers >/dev/null 2>&1; then
    echo "install.sh: requirements already installed in $venv"
else
    "$venv/bin/python" -m pip install --disable-pip-version-check -q --upgrade pip
    "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$req"
    echo "$want" > "$stamp"
fi

"$venv/bin/python" - <<'PY'
import casadi, sympy, numpy, pinocchio, sys
print(f"install.sh: python {sys.version.split()[0]}, casadi {casadi.__version__}, "
      f"sympy {sympy.__version__}, numpy {numpy.__version__}, pin {pinocchio.__version__}")
PY

# The C++ peer (pinocchio_cpp.py) compiles against the pin wheel's C++ library and headers.
"$venv/bin/python" - <<'PY'
import sys, sysconfig
from pathlib import Path
p = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
need = {"Pinocchio headers": p / "include/pinocchio", "Pinocchio libraries": p / "lib/libpinocchio_default.so",
        "Eigen headers (cmeel-eigen)": p / "include/eigen3/Eigen",
        "urdfdom headers (cmeel-urdfdom-headers)": p / "include/urdfdom_headers"}
missing = [f"{k} ({v})" for k, v in need.items() if not v.exists()]
if missing:
    sys.exit("install.sh: missing for the C++ peer: " + "; ".join(missing))
print(f"install.sh: Pinocchio C++ prefix {p}")
PY

if ! command -v "${CXX:-g++}" >/dev/null 2>&1; then
    echo "install.sh: warning: no '${CXX:-g++}' on PATH; the Pinocchio C++ peer (pinocchio_cpp.py) needs it (set CXX)" >&2
fi

if ! command -v cc >/dev/null 2>&1; then
    echo "install.sh: warning: no 'cc' on PATH; the CasADi C-codegen timing will be skipped" >&2
fi
