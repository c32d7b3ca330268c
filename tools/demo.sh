#!/usr/bin/env bash
# Set up the environment (if needed) and run the demo.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/tools/bootstrap.sh"
exec "$root/.venv/bin/robot-pip-planner" demo "$@"
