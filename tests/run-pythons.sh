#!/usr/bin/env bash
# The whole suite on the oldest and the newest Python that pyproject.toml supports.
#
# `requires-python = ">=3.11"`: a class meets 3.11 on older laptops, 3.12 on Colab and 3.13 on
# new laptops. This script makes one virtual environment per interpreter, installs the tested
# set (constraints.txt) as the Quickstart does, prints the versions, and runs `python -m pytest`.
#
# Usage: bash tests/run-pythons.sh [PYTHON ...]
#   default: 3.11 and 3.13 from pyenv (`pyenv root`/versions/3.11.*, 3.13.*), else python3.11
#   and python3.13 on PATH. Each venv is .venv-pyXY, made anew. Extra arguments after `--` go to
#   pytest, e.g. `bash tests/run-pythons.sh -- -x -q tests/test_mdp.py`.
set -euo pipefail
cd "$(dirname "$0")/.."

pythons=()
pytest_args=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; pytest_args=("$@"); break; fi
  pythons+=("$1"); shift
done

find_python() {  # find_python 3.11 -> the newest pyenv 3.11.x, else python3.11 on PATH
  local root found=""
  if command -v pyenv >/dev/null 2>&1; then
    root="$(pyenv root)"
    found="$(ls -d "$root"/versions/"$1".* 2>/dev/null | sort -V | tail -n 1 || true)"
    [ -n "$found" ] && { echo "$found/bin/python$1"; return; }
  fi
  command -v "python$1" || { echo "run-pythons: no Python $1 found (pyenv or PATH)" >&2; exit 1; }
}
if [ "${#pythons[@]}" -eq 0 ]; then
  pythons=("$(find_python 3.11)" "$(find_python 3.13)")
fi

status=0
for python in "${pythons[@]}"; do
  tag="$("$python" -c 'import sys; print(f"py{sys.version_info[0]}{sys.version_info[1]}")')"
  venv=".venv-$tag"
  echo "run-pythons: $("$python" --version) -> $venv"
  rm -rf "$venv"
  "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install -q -c constraints.txt -e ".[test]"
  "$venv/bin/python" -m pip list --format=freeze \
    | grep -iE '^(numpy|pandas|matplotlib|numba|llvmlite|gymnasium|jupyterlab|pytest)==' \
    | sed 's/^/  /'
  if "$venv/bin/python" -m pytest "${pytest_args[@]}"; then
    echo "run-pythons: $tag passed"
  else
    echo "run-pythons: $tag FAILED"
    status=1
  fi
done
exit $status
