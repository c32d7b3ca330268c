# One physical move of the arm: the links it turns and their directions before and after.
# Directions are E, N or S, one letter per link, in the order of `links`.
# Example: links [3, 4], from_directions "NE", to_directions "EN" (switching a corner).
# A system's move: `links` are the 1-based indices (in the system's vertex order) of its
# generator's cells, and the directions are the local states on those cells.

# 1-based link indices, counted from the base.
uint32[] links
# Directions of those links before the move.
string from_directions
# Directions of those links after the move.
string to_directions
