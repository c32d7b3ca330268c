# A command to the arm: carry out these moves, each over its own interval of time.
# Move k starts starts[k] seconds after the command is accepted and takes durations[k]
# seconds.  The arm rejects it (and stays put) unless expected_state equals its state,
# there are moves, and at every instant the moves in progress are legal on the state the
# moves ended so far lead to and pairwise commute there (else CommandStatus code
# REJECTED_BAD_SCHEDULE, like times that are not one finite start and duration per move
# in range).  Answered on arm/command_status like a MoveCommand, under the same sequence
# numbers per commander.

std_msgs/Header header
# Who sends the command (see MoveCommand).
string commander
# Strictly increasing per commander, shared with MoveCommand.
uint64 sequence
# Direction word the sender believes the arm is in.
string expected_state
robot_pip_planner_interfaces/Move[] moves
# Seconds from the command's start to each move's start: finite, >= 0, one per move.
float64[] starts
# Seconds each move takes: finite, > 0, one per move; every start + duration at most the
# arm's max_command_duration.
float64[] durations
