"""``python -m robot_pip_planner`` runs the command-line interface."""
import sys

from .cli import main

sys.exit(main())
