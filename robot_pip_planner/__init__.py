"""robot_pip_planner: optimal motion planning for CAT(0) reconfigurable systems.

The core (this package, minus ``robot_pip_planner.ros``) never imports ROS: it needs
numpy and networkx, scipy for the Euclidean metric and matplotlib for pictures (both
loaded only when used).  Its main objects are the poset with inconsistent pairs
(:class:`~robot_pip_planner.poset.pip.PIP`), the arms of the paper
(:mod:`robot_pip_planner.models.arms`) and the planner (:mod:`robot_pip_planner.planning.planner`).
"""
__version__ = "0.1.0"
