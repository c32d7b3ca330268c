"""Goals answered at once all reach the client (SafeActionClient, spun by a
multi-threaded executor).  A regression test: the race it closes — a response taken by
another thread before the goal's future is filed — is too narrow to trigger on demand."""
from __future__ import annotations

from ros_support import Execution, start_pair


def test_many_quick_goals_all_get_their_answers(ros, node_processes):
    pair = start_pair(node_processes, ros, ns="/quickgoals", links=3, time_scale=0.0, move_duration=0.01)
    for k in range(30):  # the arm is already there: each goal is answered immediately
        goal = "home" if k % 2 else "{3}"
        _status, result = Execution(ros, pair, goal, timeout=5).result(timeout=10)
        assert result.success, result.message + pair.logs()
