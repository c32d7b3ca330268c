"""The ROS 2 layer of robot_pip_planner: nodes, parameters and message conversions.

Nothing in the core imports this package.  Modules:

``conversions``   core values <-> robot_pip_planner_interfaces / standard messages,
                  and the joint angles of a direction word.
``params``        the arm parameters shared by both nodes, declared with descriptors.
``planner_node``  the planner node (``planner_node`` entry point).
``planner_services``  its services ``~/plan`` and ``~/get_pip``.
``guard``         no callback ends a node; short messages, bounded request strings.
``offload``       slow plans in worker threads, awaited by the node's coroutines.
``arm_watch``     the arm's DDS liveliness and the count of arms on its topics.
``qos``           the QoS profiles of the topics and services (the arm's liveliness lease).
``sim_arm_node``  the simulated arm (``sim_arm_node`` entry point) around
                  ``app.simulated_arm``.
``command_intake``  the arm's commands from its two topics, drained in batches.
``arm_joints``    the arm's ``joint_states`` and markers from the motion model.
``arm_link``      the command protocol's link over DDS (the planner's and bag replay's).
``state_file``    the arm's state kept across restarts, written atomically (no rclpy).
``markers``       RViz markers of an arm and its grid.
``runtime``       a node spun in a background thread (used by bag recording and replay).
``demo_client``   the demo's client: plan and execute through the planner node.
``waits``         coroutines of a node waiting for a condition on its messages.
``bag_recorder``  ``bag record``: subscribe and write a bag.
``bag_replay``    ``bag replay``: send a bag's commands into a live arm.

Every topic, service and action is created with a relative name, so
``--ros-args -r __ns:=/robot1`` moves a planner and its arm under ``/robot1``.
"""
