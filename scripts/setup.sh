#!/usr/bin/env bash
# Sets up everything btstudio needs, idempotently: the Debian libraries Qt and OpenGL need
# (scripts/debian-packages.txt), a virtual environment in .venv, and the package in it.
set -euo pipefail
cd "$(dirname "$0")/.."

PY=${PYTHON:-python3}
if ! "$PY" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
  echo "btstudio setup: needs Python 3.11 or newer as '$PY' (set PYTHON=...)" >&2
  exit 1
fi

if command -v dpkg-query >/dev/null 2>&1; then
  missing=()
  while read -r pkg; do
    [ -z "$pkg" ] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < <(grep -v '^\s*#' scripts/debian-packages.txt)
  if ! "$PY" -c 'import ensurepip' >/dev/null 2>&1; then
    missing+=("python3-venv")
  fi
  if [ ${#missing[@]} -gt 0 ]; then
    echo "btstudio setup: installing Debian packages: ${missing[*]}"
    if [ "$(id -u)" = 0 ]; then
      apt-get update -qq
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
      sudo apt-get update -qq
      sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    else
      echo "btstudio setup: please install: sudo apt-get install ${missing[*]}" >&2
      exit 1
    fi
  fi
else
  echo "btstudio setup: not a Debian system; make sure the libraries in scripts/debian-packages.txt are installed"
fi

if [ ! -x .venv/bin/python ]; then
  echo "btstudio setup: creating .venv"
  "$PY" -m venv .venv
fi
stamp=.venv/.btstudio-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
  echo "btstudio setup: installing btstudio and its dependencies into .venv"
  log=.venv/pip-install.log
  if ! { .venv/bin/python -m pip install -q --upgrade pip \
         && .venv/bin/python -m pip install -q -e '.[dev,bench]'; } >"$log" 2>&1; then
    cat "$log" >&2
    echo "btstudio setup: installing into .venv failed (log above, also in $log)" >&2
    exit 1
  fi
  touch "$stamp"
fi
