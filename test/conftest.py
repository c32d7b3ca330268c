"""Shared fixtures of the test suite.

Every test run gets its own ``ROS_DOMAIN_ID`` from the domain coordinator (held
until the run ends, so two test runs on one machine never see each other) and keeps
discovery on this host.  Node processes started by tests inherit both.  The
helpers behind the fixtures are in ``ros_support``.
"""
from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from ros_support import Pair, ProcessGroup, RosClient, start_pair


@pytest.fixture(scope="session", autouse=True)
def ros_domain(tmp_path_factory: pytest.TempPathFactory) -> Iterator[int]:
    """Reserve a ROS_DOMAIN_ID for this test run and keep DDS on localhost."""
    from domain_coordinator import domain_id

    keys = ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_LOG_DIR")
    saved = {k: os.environ.get(k) for k in keys}
    with domain_id() as did:
        os.environ["ROS_DOMAIN_ID"] = str(did)
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ["ROS_LOG_DIR"] = str(tmp_path_factory.mktemp("ros_log"))
        try:
            yield did
        finally:
            for key, value in saved.items():
                if value is None:
                    os.environ.pop(key, None)
                else:
                    os.environ[key] = value


@pytest.fixture
def node_processes(tmp_path: Path) -> Iterator[ProcessGroup]:
    """Start node processes for one test; all are stopped at teardown."""
    group = ProcessGroup(tmp_path)
    yield group
    group.stop_all()


@pytest.fixture(scope="module")
def module_processes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ProcessGroup]:
    """Like :func:`node_processes`, shared by the tests of one module."""
    group = ProcessGroup(tmp_path_factory.mktemp("nodes"))
    yield group
    group.stop_all()


@pytest.fixture(scope="session")
def ros(ros_domain: int) -> Iterator[RosClient]:
    """One rclpy node in the test process for the whole run."""
    client = RosClient()
    yield client
    client.close()


@pytest.fixture(scope="module")
def strip_pair(module_processes: ProcessGroup, ros: RosClient) -> Pair:
    """A strip arm with 9 links and its planner, in no namespace, for one module."""
    return start_pair(module_processes, ros)
