"""Reconfigurable systems, their explicit state complexes, CAT(0) decisions and PIPs.

Modules, one topic each:

``model``     generators and systems (section ``sec:prelim``), with guards
``yaml_io``   the YAML format (documented there, with an example)
``complex``   the explicit state complex by breadth-first search
``rows``      its states as rows of label indices, and their hashable keys
``cat0``      Gromov's test, the hyperplane/PIP test, PIP extraction
``shorten``   Abrams--Ghrist path shortening
``library``   the shipped systems
``system_model``  a CAT(0) system as a model the planner plans on (:class:`~.system_model.SystemModel`)

Nothing here imports ROS.
"""
from .cat0 import (
    Decision,
    ExplicitCubeComplex,
    ExtractedPIP,
    NotCAT0Error,
    Witness,
    decide,
    extract_pip,
    gromov_decision,
    hyperplane_decision,
    link_flag_witness,
)
from .complex import DEFAULT_MAX_STATES, StateComplex, StateLimitError, explore
from .library import (
    SYSTEMS,
    ArmSystem,
    arm_system,
    hexagonal_robot,
    hopping_particles,
    make_system,
    repellent_particles,
    snake,
)
from .model import Generator, ReconfigurableSystem, SystemDefinitionError
from .shorten import ShortenResult, shorten
from .yaml_io import load_system, load_system_text

__all__ = [
    "ArmSystem",
    "DEFAULT_MAX_STATES",
    "Decision",
    "ExplicitCubeComplex",
    "ExtractedPIP",
    "Generator",
    "NotCAT0Error",
    "ReconfigurableSystem",
    "SYSTEMS",
    "ShortenResult",
    "StateComplex",
    "StateLimitError",
    "SystemDefinitionError",
    "Witness",
    "arm_system",
    "decide",
    "explore",
    "extract_pip",
    "gromov_decision",
    "hexagonal_robot",
    "hopping_particles",
    "hyperplane_decision",
    "link_flag_witness",
    "load_system",
    "load_system_text",
    "make_system",
    "repellent_particles",
    "shorten",
    "snake",
]
