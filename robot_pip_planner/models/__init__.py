"""What the planner plans on: the robots of the paper and any PIP (a CAT(0) system is a
model too: :class:`robot_pip_planner.systems.system_model.SystemModel`).

``base``      the declared interface: the :class:`Model` and PIP-view protocols, the
              :class:`Move` of an arm, vertical sets (positions and their notation)
``grid``      what every arm of unit links in a grid shares (:class:`~.grid.Arm`)
``particle_arm``  arms whose PIP is a stack of particle chains (:class:`~.particle_arm.ParticleArm`)
``arms``      the quadrant and strip arms (QR_n, SR_n) and the registry of arms
``tunnel``    the arm in a tunnel of width w and its lazy coral PIP
``geometry``  plane geometry of an arm: joints, grid, partial moves, particles, sizes, walls
``motion``    the arm in space: the pose of every link at rest and during moves
``kinematics`` the robot model's chain of joints: values for a pose, rates, forward kinematics
``urdf``      the arm as a URDF robot model (links, joints, walls)
``moves``     a plan's moves as arrays: the :class:`~.moves.MoveTable` protocol, an arm's
              :class:`~.moves.MoveArrays`
``pip_file``  planning on any PIP, read from a JSON or YAML file: the file; its model
              (``pip_model``), names and state text (``pip_notation``), toggles (``pip_moves``)
``counting``  exact f-vectors of the arms' state complexes, without listing states
"""
from .base import AnyModel, Model, ModelMove, Move, PIPView

__all__ = ["AnyModel", "Model", "ModelMove", "Move", "PIPView"]
