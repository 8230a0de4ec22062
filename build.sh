#!/usr/bin/env bash
# ./build.sh        set up .venv (pinned) and build the single executable ./pico
# ./build.sh test   set up .venv when needed and run the whole suite: pytest, ruff, mypy
# ./build.sh env    only set up .venv
# Both are quick when nothing changed: the venv is rebuilt only when
# requirements.txt changes, the binary only when a source file is newer than it.
set -euo pipefail
cd "$(dirname "$0")"

PYTHON=${PYTHON:-python3.11}
VENV=.venv
STAMP=$VENV/.requirements.sha1

put_checkout_on_path() {
  # The checkout on the venv's path (src/ for the controller, the root for sim/,
  # tests/ and benchmarks/), so every script run with .venv/bin/python finds them.
  # Written on every run: cheap, and right even after the checkout moved.
  local site
  site=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  printf '%s\n%s\n' "$PWD/src" "$PWD" >"$site/pico-checkout.pth"
}

setup_env() {
  local want
  want=$(sha1sum requirements.txt | cut -d' ' -f1)
  if [[ -x $VENV/bin/python && -f $STAMP && "$(cat "$STAMP")" == "$want" ]]; then
    put_checkout_on_path
    return 0
  fi
  if ! command -v "$PYTHON" >/dev/null 2>&1; then
    echo "build.sh: $PYTHON not found; pico needs Python 3.11 (set PYTHON=/path/to/python3.11)" >&2
    exit 2
  fi
  echo "build.sh: creating $VENV with pinned requirements" >&2
  rm -rf "$VENV"
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r requirements.txt
  echo "$want" >"$STAMP"
  put_checkout_on_path
}

sources_newer_than() {
  # true when any input of the binary is newer than $1
  [[ ! -e $1 ]] && return 0
  [[ -n "$(find src sim config.toml build.sh requirements.txt -newer "$1" -print -quit)" ]]
}

build_binary() {
  if ! sources_newer_than pico; then
    echo "build.sh: ./pico is up to date" >&2
    return 0
  fi
  echo "build.sh: building ./pico with PyInstaller (onefile)" >&2
  # --collect-submodules serial.urlhandler: pyserial loads socket:// and loop://
  # handlers by name, which PyInstaller cannot see. Never --strip: it breaks OpenBLAS.
  "$VENV/bin/pyinstaller" --noconfirm --clean --log-level WARN --onefile --name pico \
    --distpath build/dist --workpath build/work --specpath build \
    --collect-submodules serial.urlhandler \
    --paths src --collect-submodules pico --collect-submodules sim \
    --add-data "$PWD/config.toml:." \
    --add-data "$PWD/sim/worlds:sim/worlds" \
    --exclude-module matplotlib --exclude-module tkinter --exclude-module zstandard.backend_cffi \
    --exclude-module pytest --exclude-module hypothesis --exclude-module mypy \
    src/pico/__main__.py
  mv build/dist/pico ./pico
}

run_tests() {
  local rc=0
  # pytest-asyncio and looptime run the timed tests in virtual time.
  "$VENV/bin/python" -m pytest -q -p looptime "$@" || rc=$?
  "$VENV/bin/ruff" check . || rc=$?
  "$VENV/bin/ruff" format --check . || rc=$?
  "$VENV/bin/mypy" || rc=$?
  return $rc
}

case "${1:-build}" in
  build) setup_env; build_binary ;;
  test) shift; setup_env; run_tests "$@" ;;
  env) setup_env ;;
  *) echo "usage: ./build.sh [build|test [pytest args]|env]" >&2; exit 2 ;;
esac
