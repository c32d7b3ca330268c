"""What the planner plans on: the robots of the paper and any CAT(0) system.

``base``      the :class:`Move` type shared by every model
``arms``      the quadrant and strip arms (QR_n, SR_n) and their closed-form PIPs
``tunnel``    the arm in a tunnel of width w and its lazy coral PIP
``geometry``  plane geometry of an arm: joints, grid, partial moves, particles
``system``    planning on any CAT(0) reconfigurable system
"""
from .base import Move

__all__ = ["Move"]
