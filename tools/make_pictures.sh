#!/usr/bin/env bash
# Draw the pictures in docs/ from real data (run tools/bootstrap.sh first):
#   docs/plan.png  the plan of SR_9 from {2,4,6,8} to {1,9}, one panel per state
#   docs/pip.png   the PIP rerooted at {2,4,6,8}, the ideal B of {1,9} layered by
#                  the steps of the normal cube path (the plan's steps)
#   docs/flip.png  a tunnel arm in 3D half-way through a step of two corner switches
#                  and an end flip
# With --gif also docs/plan.gif, the animation of the same plan (not committed).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
py=${PYTHON:-$root/.venv/bin/python}
cd "$root"
mkdir -p docs
arm=(--arm strip --links 9)
start="{2,4,6,8}"
goal="{1,9}"
"$py" -m robot_pip_planner plan "${arm[@]}" --start "$start" --goal "$goal" --render docs/plan.png --force > /dev/null
"$py" -m robot_pip_planner pip "${arm[@]}" --root "$start" --goal "$goal" --render docs/pip.png --force > /dev/null
"$py" tools/pose_picture.py docs/flip.png --arm tunnel --links 6 --width 2 --goal NNEESS --step 6 --fraction 0.5
if [[ "${1:-}" == "--gif" ]]; then
  "$py" -m robot_pip_planner plan "${arm[@]}" --start "$start" --goal "$goal" --metric time \
    --render docs/plan.gif > /dev/null
fi
