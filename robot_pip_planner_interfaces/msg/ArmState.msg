# The state of an arm.

std_msgs/Header header
# Arm model: quadrant | strip.
string arm
# Number of links.
uint32 links
# Width of the grid the arm lives in.
uint32 width
# Direction word, one letter (E, N or S) per link from the base.
string word
# The paper's label: the 1-based positions of the vertical links.
uint32[] vertical
# Sequence number of the last command applied (0: none yet).
uint64 last_command
