"""Python policies inside the sweep engine: stored in results.sqlite beside the suite's own
policies, read back by results() and `socnav compare`, identical for 1 and 2 workers."""
import math
import subprocess

import pytest

import socnav
from conftest import BINARY, FRONTAL, SOURCE


def toward_goal(obs):
    gx, gy = obs["goal"]
    return (0.8, max(-1.0, min(1.0, 1.5 * math.atan2(gy, gx))))


def sees_frames(obs):
    img = obs["image"]
    assert img.shape == (384, 384, 3) and img.dtype.name == "uint8"
    return "The robot should continue moving forward at a moderate speed."


def broken(obs):
    return 1 / 0


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    d = tmp_path_factory.mktemp("suite")
    path = d / "small.yaml"
    path.write_text(f"""format: socnav/suite@1
name: small
scenarios: [{FRONTAL}, {SOURCE / 'scenarios' / 'canonical' / 'narrow_hallway.yaml'}]
seeds: 2
policies: [goal-straight]
""")
    return path


@pytest.fixture(scope="module")
def swept(suite, tmp_path_factory):
    out1 = tmp_path_factory.mktemp("j1")
    out2 = tmp_path_factory.mktemp("j2")
    pol = {"mine": toward_goal}
    s1 = socnav.sweep(suite, policies=pol, jobs=1, out=out1, render=False)
    s2 = socnav.sweep(suite, policies=pol, jobs=2, out=out2, render=False)
    return s1, s2, out1, out2


def test_python_policy_stored_beside_the_suite_policies(swept):
    s1, _, out1, _ = swept
    assert s1["ran"] == 8 and s1["failed"] == 0
    res = socnav.results(out1)
    ep = res.episodes
    assert len(ep) == 8 and set(ep["policy"]) == {"goal-straight", "mine"}
    assert (ep["status"] == "ok").all()
    assert set(ep["outcome"]) <= {"success", "collision", "timeout"}
    m = res.metrics
    assert len(m) == 8 and "success" in m.columns and "path_length" in m.columns
    assert len(res.metric_names) > 10 and res.meta["suite"] == "small"
    mine = m[m["policy"] == "mine"]
    assert mine["path_length"].min() > 1.0  # it moved
    # Policies registered for the sweep only.
    assert "mine" not in socnav.policy_names()


def test_one_and_two_workers_give_identical_results(swept):
    _, s2, out1, out2 = swept
    assert s2["ran"] == 8
    assert (out1 / "results.csv").read_text() == (out2 / "results.csv").read_text()


def test_socnav_compare_shows_the_python_policy(swept):
    _, _, out1, _ = swept
    r = subprocess.run([str(BINARY / "socnav"), "compare", str(out1)], capture_output=True,
                       text=True, check=True)
    assert "mine" in r.stdout and "goal-straight" in r.stdout


def test_frames_reach_python_and_errors_become_failed_episodes(suite, tmp_path):
    socnav.sweep(suite, policies={"eyes": sees_frames, "broken": broken}, jobs=2, out=tmp_path,
                 baselines=False, seeds=1, max_time=3.0)
    ep = socnav.results(tmp_path).episodes
    assert len(ep) == 4
    eyes = ep[ep["policy"] == "eyes"]
    assert (eyes["status"] == "ok").all()
    bad = ep[ep["policy"] == "broken"]
    assert (bad["status"] == "failed").all()
    assert bad["error"].str.contains("ZeroDivisionError").all()


def test_sweep_input_errors(suite, tmp_path):
    with pytest.raises(ValueError, match="not callable"):
        socnav.sweep(suite, policies={"x": 3}, out=tmp_path)
    with pytest.raises(ValueError, match="already exists"):
        socnav.sweep(suite, policies={"stop": toward_goal}, out=tmp_path)
