# A command to the arm: apply these moves simultaneously.
# The arm rejects it (and stays put) unless expected_state equals its state, every
# move is legal there and the moves pairwise commute.

std_msgs/Header header
# Who sends the command (e.g. the planner's node name; empty is a commander too).
string commander
# Strictly increasing per commander: a number not larger than the commander's last one
# is rejected as stale (CommandStatus.REJECTED_STALE).
uint64 sequence
# Direction word the sender believes the arm is in.
string expected_state
robot_pip_planner_interfaces/Move[] moves
# Seconds the step should take: finite, >= 0 and <= the arm's max_command_duration.
float64 duration
