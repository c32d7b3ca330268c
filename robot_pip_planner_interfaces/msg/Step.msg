# A step of a plan: moves done simultaneously (they pairwise commute: a cube of the
# state complex), and the arm's state after the step.

robot_pip_planner_interfaces/Move[] moves
# Direction word (one letter E/N/S per link) after the step.
string state
