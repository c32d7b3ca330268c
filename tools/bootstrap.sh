#!/usr/bin/env bash
# Create (or refresh) the project's virtual environment in .venv:
#   1. the Python requirements (numpy, networkx, ..., ROS 2 Jazzy from wheels),
#   2. this package in editable mode,
#   3. the companion package robot_pip_planner_interfaces, built with cmake against
#      the venv and installed into the venv prefix (so nothing needs sourcing).
# Idempotent: a second run with nothing changed only compares two stamps.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$root/.venv"
py=${PYTHON:-python3}
iface="$root/robot_pip_planner_interfaces"

# A Python started from another ROS-wheels venv passes these on; they would make the
# venv's interpreter skip setting up its own library path.
unset _ROS_WHEELS_BOOTSTRAP_COMPLETE

mkdir -p "$venv"
# Two bootstraps at once (a test run and a demo) must not both install.
exec 9>"$venv/.bootstrap.lock"
flock 9

if [[ ! -x "$venv/bin/python" ]]; then
  "$py" -m venv "$venv"
fi

quiet_pip() {
  # pip's notes about unusable index locations are noise here; errors still show.
  "$venv/bin/python" -m pip "$@" 2>&1 | { grep -v "^WARNING: Location '" || true; }
}

stamp="$venv/.robot_pip_planner-stamp"
want=$(cat "$root/requirements.txt" "$root/setup.py" "$0" | sha256sum | cut -d' ' -f1)
if [[ ! -f "$stamp" || $(cat "$stamp") != "$want" ]]; then
  quiet_pip install -q --upgrade pip
  quiet_pip install -q -r "$root/requirements.txt"
  quiet_pip install -q --no-deps -e "$root"
  echo "$want" > "$stamp"
fi

istamp="$venv/.robot_pip_planner_interfaces-stamp"
iwant=$( { cat "$root/requirements.txt" "$0"; cd "$iface" && find . -type f | LC_ALL=C sort | xargs sha256sum; } \
  | sha256sum | cut -d' ' -f1)
if [[ ! -f "$istamp" || $(cat "$istamp") != "$iwant" ]]; then
  echo "bootstrap: building robot_pip_planner_interfaces" >&2
  build="$venv/build/robot_pip_planner_interfaces"
  log="$venv/build/robot_pip_planner_interfaces.log"
  # Remove what a previous build installed (pip does not know about it).
  if [[ -f "$build/install_manifest.txt" ]]; then
    xargs -d '\n' rm -f < "$build/install_manifest.txt"
  fi
  rm -rf "$build"
  mkdir -p "$build"
  if ! (
    export AMENT_PREFIX_PATH="$venv"
    unset CMAKE_PREFIX_PATH COLCON_PREFIX_PATH
    cmake -S "$iface" -B "$build" \
      -DCMAKE_PREFIX_PATH="$venv" -DCMAKE_INSTALL_PREFIX="$venv" \
      -DPython3_EXECUTABLE="$venv/bin/python" -DBUILD_TESTING=OFF \
      -DCMAKE_BUILD_TYPE=Release
    cmake --build "$build" -j "$(nproc)"
    cmake --install "$build"
  ) > "$log" 2>&1; then
    tail -n 60 "$log" >&2
    echo "bootstrap: building robot_pip_planner_interfaces failed; full log: $log" >&2
    exit 1
  fi
  echo "$iwant" > "$istamp"
fi
