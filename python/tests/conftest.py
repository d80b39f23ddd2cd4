"""Shared fixtures: the build's socnav package on sys.path, the source tree, small scenarios."""
import os
import pathlib
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("SOCNAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("SOCNAV_BINARY_DIR", SOURCE / "build"))
sys.path.insert(0, str(BINARY / "python"))

import socnav  # noqa: E402

FRONTAL = SOURCE / "scenarios" / "canonical" / "frontal_approach.yaml"

EMPTY_ROOM = """format: socnav/scenario@1
name: empty_room
map:
  walls:
    - [[0, -2], [8, -2]]
    - [[0, 2], [8, 2]]
    - [[0, -2], [0, 2]]
    - [[8, -2], [8, 2]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [5.0, 0.0]
  max_speed: 1.0
crowd:
  model: simple
  people:
    - start: [7.0, 1.5]
      behaviour: {type: stand}
time_limit: 30
physics_dt: 0.05
decision_period: 0.5
"""

BLOCKED = """format: socnav/scenario@1
name: blocked
map:
  walls:
    - [[0, -2], [8, -2]]
    - [[0, 2], [8, 2]]
    - [[0, -2], [0, 2]]
    - [[8, -2], [8, 2]]
robot:
  start: [1.0, 0.0, 0.0]
  goal: [7.0, 0.0]
crowd:
  model: simple
  people:
    - start: [3.0, 0.0]
      behaviour: {type: stand}
time_limit: 30
physics_dt: 0.05
decision_period: 0.5
"""


@pytest.fixture(scope="session")
def frontal():
    return socnav.load_scenario(str(FRONTAL))


def _write(tmp_path_factory, name, text):
    path = tmp_path_factory.mktemp("scenarios") / (name + ".yaml")
    path.write_text(text)
    return socnav.load_scenario(str(path))


@pytest.fixture(scope="session")
def empty_room(tmp_path_factory):
    return _write(tmp_path_factory, "empty_room", EMPTY_ROOM)


@pytest.fixture(scope="session")
def blocked(tmp_path_factory):
    return _write(tmp_path_factory, "blocked", BLOCKED)
