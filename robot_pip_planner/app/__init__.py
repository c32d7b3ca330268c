"""The application layer: the one path from a request to the core, shared by the command
line, the ROS nodes and bag replay.

Modules, one job each:

``protocol``   the command protocol's values: commands, status codes, state reports
``tracker``    a commander's view of one arm (its reports and the answers it heard)
``links``      how a commander reaches an arm: the ``ArmLink`` protocol, an in-process arm
``commander``  send a command and wait for its answer; number a commander's commands
``executor``   execute a goal: plan, send step by step, replan after a failure

Nothing here imports ROS; the nodes (:mod:`robot_pip_planner.ros`) convert messages
and parameters and call these.
"""
