# The arm's answer to a MoveCommand or a ScheduleCommand.
#
# A command that starts a motion is answered twice: ACCEPTED when it starts and DONE when
# the arm reached the new state; an instantaneous one only with DONE.  Every other code
# is a rejection (code >= REJECTED_BUSY) and leaves the arm's state untouched.  Decide on
# `code`; `message` is for people (it quotes at most about 60 characters of the command).

uint8 ACCEPTED=1
uint8 DONE=2
# The arm is carrying out another command.
uint8 REJECTED_BUSY=10
# The sequence number is not larger than the last one of the same commander.
uint8 REJECTED_STALE=11
# Same commander and sequence number as the command being carried out (which goes on).
uint8 REJECTED_DUPLICATE=12
# expected_state is not the arm's state.
uint8 REJECTED_WRONG_STATE=13
# A move is illegal, or the moves do not commute, or there are none.
uint8 REJECTED_ILLEGAL_MOVE=14
# The duration is not finite, negative, or above the arm's max_command_duration.
uint8 REJECTED_BAD_DURATION=15
# A string or array of the command is longer than the arm allows.
uint8 REJECTED_MALFORMED=16
# The arm failed unexpectedly while handling the command (it keeps running).
uint8 REJECTED_INTERNAL=17
# The arm cannot save its state (its state file): it takes no command until a save succeeds.
uint8 REJECTED_CANNOT_PERSIST=18
# A ScheduleCommand's times are not one finite start >= 0 and duration > 0 per move within
# max_command_duration, or some move starts where it is not legal or does not commute with
# the moves then in progress.
uint8 REJECTED_BAD_SCHEDULE=19

uint64 sequence
# The commander of the command answered (see MoveCommand).
string commander
# ACCEPTED or DONE.
bool accepted
uint8 code
# Why a command was rejected, or "ok" (DONE), or how long the motion takes (ACCEPTED).
string message
# Direction word of the arm after handling the command.
string state
