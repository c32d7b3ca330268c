# A command to the arm: apply these moves simultaneously.
# The arm rejects it (and stays put) unless expected_state equals its state, every
# move is legal there and the moves pairwise commute.

std_msgs/Header header
# Strictly increasing per sender; a repeated sequence number is ignored.
uint64 sequence
# Direction word the sender believes the arm is in.
string expected_state
robot_pip_planner_interfaces/Move[] moves
# Seconds the step should take.
float64 duration
