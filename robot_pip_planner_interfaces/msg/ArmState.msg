# The state of an arm (or of a reconfigurable system simulated as one).

std_msgs/Header header
# Model: quadrant | strip | tunnel, or the name of a system (the planner's system_file).
string arm
# Size of a state word: the number of links (for a system: its number of vertices).
uint32 links
# Width of the grid the arm lives in (0: a system, which has no grid).
uint32 width
# Direction word, one letter (E, N or S) per link from the base (a system: its word of
# labels, one per vertex, in the system's vertex order).
string word
# The vertical set (the paper's label of the state): the 1-based positions of the
# vertical links (empty for a system).
uint32[] vertical
# Sequence number of the last command applied (0: none yet).
uint64 last_command
