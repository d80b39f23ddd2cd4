"""Env: Gymnasium's reset/step contract, actions of every kind, rewards, determinism, and an
episode driven by sentences equal byte for byte to `socnav run`'s."""
import json
import math
import subprocess

import numpy as np
import pytest

import socnav
from conftest import BINARY, FRONTAL

FORWARD = "The robot should continue moving forward at a moderate speed."


def test_reset_step_contract(frontal):
    env = socnav.Env(frontal, seed=0, camera={"width": 64, "height": 48})
    out = env.reset()
    assert isinstance(out, tuple) and len(out) == 2
    obs, info = out
    assert isinstance(info, dict) and info["t"] == 0.0 and info["outcome"] == "running"
    assert obs["image"].shape == (48, 64, 3) and obs["image"].dtype == np.uint8
    assert obs["image"].std() > 0  # a real frame, not a blank buffer
    assert obs["robot"].shape == (5,) and obs["robot"].dtype == np.float64
    np.testing.assert_allclose(obs["robot"][:3], frontal.start)
    # Goal (13, 0) seen from (1, 0) heading 0: 12 m straight ahead.
    np.testing.assert_allclose(obs["goal"], [12.0, 0.0])
    people = obs["privileged"]["people"]
    assert people.shape == (1, 7) and people[0, 6] == 1.0
    out = env.step((0.5, 0.0))
    assert isinstance(out, tuple) and len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    assert not terminated and not truncated
    assert info["t"] == pytest.approx(frontal.decision_period)  # one step = one decision period
    assert info["decision"]["plan_status"] == "direct"
    assert obs["robot"][0] > 1.0 and obs["goal"][0] < 12.0
    assert obs["image"].shape == (48, 64, 3)


def test_spaces_describe_observations(frontal):
    env = socnav.Env(frontal, render=True)
    desc = env.space_description
    assert desc["observation"]["image"]["shape"] == (384, 384, 3)
    assert desc["observation"]["image"]["dtype"] == "uint8"
    assert desc["action"]["shape"] == (2,)
    assert "turn_left" in env.action_language["maneuvers"]
    obs, _ = env.reset()
    for key in ("image", "robot", "goal"):
        assert tuple(desc["observation"][key]["shape"]) == obs[key].shape
    no_render = socnav.Env(frontal, render=False)
    assert "image" not in no_render.space_description["observation"]
    assert "image" not in no_render.reset()[0]


def test_truncated_at_time_limit(frontal):
    env = socnav.Env(frontal, render=False, max_time=2.0)
    env.reset()
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step((0.0, 0.0))
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated
    assert steps == 4 and info["t"] == pytest.approx(2.0)
    assert info["outcome"] == "timeout" and "metrics" in info
    with pytest.raises(RuntimeError, match="reset"):
        env.step((0.0, 0.0))


def test_terminated_on_goal_with_success_reward(empty_room):
    env = socnav.Env(empty_room, render=False)
    env.reset()
    rewards = []
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(FORWARD)
        rewards.append(reward)
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["outcome"] == "success" and rewards[-1] == 1.0
    assert all(r == 0.0 for r in rewards[:-1])  # nobody near: no discomfort
    assert info["metrics"]["success"] == 1.0


def test_terminated_on_collision_with_penalty_and_discomfort(blocked):
    env = socnav.Env(blocked, render=False)
    env.reset()
    rewards = []
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step((1.0, 0.0))
        rewards.append((reward, info["dmin"]))
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["outcome"] == "collision" and rewards[-1][0] == -0.25
    assert any(e["kind"] == "collision_person" for e in info["events"])
    # Before the contact: discomfort (dmin - 0.2) * 0.5 * dt exactly when closer than 0.2 m.
    for reward, dmin in rewards[:-1]:
        expected = (dmin - 0.2) * 0.5 * blocked.decision_period if dmin < 0.2 else 0.0
        assert reward == pytest.approx(expected)
    custom = socnav.Env(blocked, render=False, reward={"collision": -1.0})
    custom.reset()
    while True:
        _, reward, terminated, truncated, _ = custom.step((1.0, 0.0))
        if terminated or truncated:
            break
    assert reward == -1.0


@pytest.mark.parametrize("action, reason", [
    ("banana bread", "does not parse"),
    ("", "does not parse"),
    ({"maneuver": "fly"}, "unknown maneuver"),
    ({"maneuver": "turn_left", "speed": "warp"}, "unknown speed"),
    ({"speed": "slow"}, "needs 'maneuver'"),
    ({"maneuver": "stop", "colour": "red"}, "unknown key"),
    ((math.nan, 0.0), "finite"),
    ((1.0, 2.0, 3.0), "answer sentence"),
    (object(), "answer sentence"),
    (None, "answer sentence"),
])
def test_bad_actions_raise_value_error(frontal, action, reason):
    env = socnav.Env(frontal, render=False)
    env.reset()
    with pytest.raises(ValueError, match=reason):
        env.step(action)
    env.step((0.2, 0.0))  # the env is still usable


def test_actions_sentence_dict_and_velocity(frontal):
    env = socnav.Env(frontal, render=False)
    env.reset()
    _, _, _, _, info = env.step("turn left slowly")
    assert info["decision"]["action"] == "The robot should turn left at a slow speed."
    assert info["decision"]["plan_status"] != "direct"  # planned by the scenario's planner
    _, _, _, _, info = env.step({"maneuver": "turn right", "speed": "moderate"})
    assert info["decision"]["action"] == "The robot should turn right at a moderate speed."
    obs, _, _, _, info = env.step(np.array([0.0, 0.5]))
    assert info["decision"]["plan_status"] == "direct"
    assert obs["robot"][4] == pytest.approx(0.5)  # yaw rate reached within the step


def test_seeded_determinism(frontal):
    def run(seed):
        env = socnav.Env(frontal, seed=seed, camera={"width": 48, "height": 48})
        frames = [env.reset()[0]]
        for a in [(0.6, 0.0), FORWARD, (0.3, 0.4), {"maneuver": "veer_right", "speed": "slow"}]:
            frames.append(env.step(a)[0])
        return frames, env.trajectory_csv()

    a, csv_a = run(7)
    b, csv_b = run(7)
    assert csv_a == csv_b
    for x, y in zip(a, b):
        assert np.array_equal(x["image"], y["image"])
        assert np.array_equal(x["robot"], y["robot"])
        assert np.array_equal(x["privileged"]["people"], y["privileged"]["people"])
    # reset(seed=s) on a used env gives the same first observation again.
    env = socnav.Env(frontal, seed=0, camera={"width": 48, "height": 48})
    env.reset(seed=7)
    env.step((1.0, 0.0))
    again, info = env.reset(seed=7)
    assert info["seed"] == 7 and np.array_equal(again["image"], a[0]["image"])
    # Without a seed, the next reset takes the next seed.
    assert env.reset()[1]["seed"] == 8


def test_sentences_replay_socnav_run_byte_for_byte(frontal, tmp_path):
    """The decisions `socnav run --policy goal-straight` made, fed back as sentences, give the
    same trajectory.csv: the Env goes through the same parser, planner and controller."""
    out = tmp_path / "run"
    subprocess.run([str(BINARY / "socnav"), "run", str(FRONTAL), "--policy", "goal-straight",
                    "--seed", "3", "--out", str(out)], check=True, capture_output=True)
    decisions = json.loads((out / "episode.json").read_text())["decisions"]
    env = socnav.Env(frontal, seed=3, render=False)
    env.reset()
    for d in decisions:
        _, _, terminated, truncated, info = env.step(d["text"])
        assert info["decision"]["plan_status"] == d["plan_status"]
        if terminated or truncated:
            break
    assert terminated or truncated
    assert env.trajectory_csv() == (out / "trajectory.csv").read_text()


def test_velocities_replay_socnav_run_byte_for_byte(frontal, tmp_path):
    """The (v, w) commands `socnav run --policy social-force` gave (episode.json's
    decisions[].velocity), sent from Python as (v, w), give the same trajectory.csv."""
    out = tmp_path / "run"
    subprocess.run([str(BINARY / "socnav"), "run", str(FRONTAL), "--policy", "social-force",
                    "--seed", "3", "--out", str(out)], check=True, capture_output=True)
    decisions = json.loads((out / "episode.json").read_text())["decisions"]
    assert decisions and all(d["plan_status"] == "direct" for d in decisions)
    env = socnav.Env(frontal, seed=3, render=False)
    env.reset()
    for d in decisions:
        v, w = d["velocity"]
        _, _, terminated, truncated, info = env.step((v, w))
        assert info["decision"]["plan_status"] == "direct"
        if terminated or truncated:
            break
    assert terminated or truncated
    assert env.trajectory_csv() == (out / "trajectory.csv").read_text()


def test_frames_equal_socnav_render(frontal, tmp_path):
    """The Env's camera frame is socnav render's PNG, pixel for pixel: at reset, and after the
    decisions socnav run made up to t = 2 s."""
    from PIL import Image
    run = tmp_path / "run"
    subprocess.run([str(BINARY / "socnav"), "run", str(FRONTAL), "--policy", "goal-straight",
                    "--seed", "3", "--out", str(run)], check=True, capture_output=True)
    decisions = json.loads((run / "episode.json").read_text())["decisions"]
    env = socnav.Env(frontal, seed=3)
    obs, _ = env.reset()
    frames = {0.0: obs["image"]}
    for d in decisions[:4]:
        obs = env.step(d["text"])[0]
    frames[obs["t"]] = obs["image"]
    assert sorted(frames) == [0.0, pytest.approx(2.0)]
    for t, image in frames.items():
        png = tmp_path / f"frame-{t:.1f}.png"
        subprocess.run([str(BINARY / "socnav"), "render", str(FRONTAL), "--t", f"{t:.1f}",
                        "--seed", "3", "--policy", "goal-straight", "--out", str(png)],
                       check=True, capture_output=True)
        expected = np.asarray(Image.open(png).convert("RGB"))
        assert image.shape == expected.shape and image.std() > 0
        assert np.array_equal(image, expected), f"t={t}: frames differ"


def test_camera_images_depth_and_ids(frontal):
    """Depth and instance ids on request: the same view as the observed frame, the person of
    frontal_approach in it with a depth near their distance, nothing else but the background
    and the map."""
    env = socnav.Env(frontal, seed=0, camera={"width": 192, "height": 144})
    obs, _ = env.reset()
    extra = env.camera_images()
    assert np.array_equal(extra["image"], obs["image"])
    depth, ids = extra["depth"], extra["ids"]
    assert depth.shape == ids.shape == (144, 192)
    assert depth.dtype == np.float32 and ids.dtype == np.uint16
    person = ids == 1  # 1 + person id 0
    assert person.sum() > 10
    robot = obs["robot"][:2]
    distance = np.linalg.norm(obs["privileged"]["people"][0][:2] - robot)
    assert np.all(depth[person] > 0.5 * distance) and np.all(depth[person] < distance + 1.0)
    assert np.isfinite(depth[ids != 0]).all()
    blind = socnav.Env(frontal, render=False)
    blind.reset()
    with pytest.raises(RuntimeError, match="render=True"):
        blind.camera_images()


def test_render_top_down(frontal):
    env = socnav.Env(frontal, render=False)
    env.reset()
    env.step(FORWARD)
    top = env.render()
    assert top.shape == (384, 384, 3) and top.dtype == np.uint8 and top.std() > 0
    assert env.render(size=128).shape == (128, 128, 3)


def test_scenarios_and_parse_action():
    from conftest import SOURCE
    found = socnav.scenarios(str(SOURCE / "scenarios" / "canonical"))
    names = [s.name for s in found]
    assert "frontal_approach" in names and len(found) >= 20
    with pytest.raises(ValueError):
        socnav.load_scenario(str(SOURCE / "no_such_file.yaml"))
    p = socnav.parse_action("please turn left slowly")
    assert p["ok"] and p["maneuver"] == "turn_left" and p["speed"] == "slow"
