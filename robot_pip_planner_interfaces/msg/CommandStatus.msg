# The arm's answer to a MoveCommand.

uint64 sequence
bool accepted
# Why a command was rejected, or "ok".
string message
# Direction word of the arm after handling the command.
string state
