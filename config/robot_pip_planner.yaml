# Parameters of the planner node and the simulated arm; each node reads the ones it
# declares and ignores the rest.
#   planner_node --ros-args --params-file config/robot_pip_planner.yaml
#   sim_arm_node --ros-args --params-file config/robot_pip_planner.yaml -p time_scale:=0.2
# Everything sits under '/**' (any node, any namespace) so that '-p name:=value' on the
# command line still overrides it (a node-specific section here would beat '-p').
# Types are strict: write 1.0 for a double.
/**:
  ros__parameters:
    # both nodes
    arm: strip            # quadrant | strip | tunnel
    links: 9
    width: 0              # 0: the arm's own (links for quadrant, 1 for strip, 2 for tunnel)
    system_file: ''       # a YAML system (or hexagonal_robot) instead of arm/links/width
    initial_state: home   # a word (NEESEENES), a label ('{1,4,7,9}', quoted) or home
    joint_prefix: joint   # joints are joint1 .. jointN
    # planner node
    move_duration: 1.0    # seconds per move
    durations: ''         # the time metric's moves, as --durations (linear:2..1*kind:corner=1,flip=0.5); '': move_duration
    step_timeout: 10.0    # extra seconds to wait for the arm before replanning
    max_replans: 3
    # simulated arm
    time_scale: 1.0       # a command takes duration * time_scale seconds
    publish_rate: 10.0    # joint_states per second
    frame_id: world
    max_command_duration: 60.0   # longer commands (and inf/nan/negative) are rejected
    state_file: ''        # resume from this file and rewrite it after every command
