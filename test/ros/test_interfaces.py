"""The generated interfaces import, and a message survives a trip through DDS."""
from __future__ import annotations

import sys
from pathlib import Path

from ros_support import wait_until


def test_interfaces_have_the_documented_fields() -> None:
    from robot_pip_planner_interfaces.action import ExecutePlan
    from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, Move, MoveCommand, ScheduleCommand, Step
    from robot_pip_planner_interfaces.srv import GetPip, PlanPath

    move = Move(links=[3, 4], from_directions="NE", to_directions="EN")
    assert list(move.links) == [3, 4]
    assert Step(moves=[move], state="EEENE").moves[0] == move
    assert set(ArmState.get_fields_and_field_types()) == {
        "header", "arm", "links", "width", "word", "vertical", "last_command"}
    assert set(MoveCommand.get_fields_and_field_types()) == {
        "header", "commander", "sequence", "expected_state", "moves", "duration"}
    assert ScheduleCommand.get_fields_and_field_types() == {
        "header": "std_msgs/Header", "commander": "string", "sequence": "uint64", "expected_state": "string",
        "moves": "sequence<robot_pip_planner_interfaces/Move>", "starts": "sequence<double>",
        "durations": "sequence<double>"}
    assert set(CommandStatus.get_fields_and_field_types()) == {
        "sequence", "commander", "accepted", "code", "message", "state"}
    codes = {name: getattr(CommandStatus, name) for name in dir(CommandStatus)
             if name.isupper() and isinstance(getattr(CommandStatus, name), int)}
    assert codes == {"ACCEPTED": 1, "DONE": 2, "REJECTED_BUSY": 10, "REJECTED_STALE": 11,
                     "REJECTED_DUPLICATE": 12, "REJECTED_WRONG_STATE": 13, "REJECTED_ILLEGAL_MOVE": 14,
                     "REJECTED_BAD_DURATION": 15, "REJECTED_MALFORMED": 16, "REJECTED_INTERNAL": 17,
                     "REJECTED_CANNOT_PERSIST": 18, "REJECTED_BAD_SCHEDULE": 19}
    assert set(PlanPath.Request.get_fields_and_field_types()) == {"start", "goal", "metric"}
    response = PlanPath.Response.get_fields_and_field_types()
    assert response["trajectory"] == "trajectory_msgs/JointTrajectory"
    assert response["steps"] == "sequence<robot_pip_planner_interfaces/Step>"
    for field in ("success", "message", "metric", "start", "goal", "num_moves",
                  "num_steps", "duration", "euclidean_length"):
        assert field in response
    pip = GetPip.Response.get_fields_and_field_types()
    for field in ("elements", "element_moves", "cover_lower", "cover_upper",
                  "inconsistent_a", "inconsistent_b", "current_ideal", "root"):
        assert field in pip
    assert set(ExecutePlan.Goal.get_fields_and_field_types()) == {"goal", "metric"}
    assert set(ExecutePlan.Feedback.get_fields_and_field_types()) == {
        "step", "num_steps", "state"}
    assert set(ExecutePlan.Result.get_fields_and_field_types()) == {
        "success", "message", "final_state"}


def test_move_command_round_trip_through_another_process(ros, node_processes) -> None:
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    echo = node_processes([sys.executable, str(Path(__file__).with_name("echo_node.py"))])
    received = ros.collect(MoveCommand, "echo/out")
    pub = ros.node.create_publisher(MoveCommand, "echo/in", 10)
    sent = MoveCommand(commander="echo test", sequence=7, expected_state="ENE", duration=0.5, moves=[
        Move(links=[1, 2], from_directions="EN", to_directions="NE"),
        Move(links=[3], from_directions="E", to_directions="S")])
    sent.header.frame_id = "base"

    def echoed() -> bool:
        assert echo.alive(), echo.output()
        if not received:
            pub.publish(sent)  # until the echo node has discovered us
        return bool(received)

    wait_until(echoed, timeout=15, interval=0.1, what="the echoed message")
    assert received[0] == sent
    ros.node.destroy_publisher(pub)
