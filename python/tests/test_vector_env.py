"""VectorEnv: batched arrays, the same episodes as single Envs on any thread count, autoreset."""
import time

import numpy as np
import pytest

import socnav

CAM = {"width": 32, "height": 32}


def test_batched_shapes_and_equal_to_single_envs(frontal, empty_room):
    n = 4
    venv = socnav.VectorEnv([frontal, empty_room], n, seed=10, camera=CAM, threads=3)
    obs, info = venv.reset()
    assert venv.num_envs == n
    assert obs["image"].shape == (n, 32, 32, 3) and obs["image"].dtype == np.uint8
    assert obs["robot"].shape == (n, 5) and obs["goal"].shape == (n, 2) and obs["t"].shape == (n,)
    assert len(obs["privileged"]["people"]) == n
    singles = [socnav.Env([frontal, empty_room][i % 2], seed=10 + i, camera=CAM) for i in range(n)]
    single_obs = [e.reset()[0] for e in singles]
    actions = [(0.6, 0.1), "The robot should slow down.", (0.0, 0.0), {"maneuver": "veer_left"}]
    for _ in range(3):
        obs, reward, terminated, truncated, info = venv.step(actions)
        assert reward.shape == (n,) and terminated.dtype == bool and truncated.dtype == bool
        for i, e in enumerate(singles):
            o, r, te, tr, _ = e.step(actions[i])
            assert np.array_equal(obs["image"][i], o["image"])
            assert np.array_equal(obs["robot"][i], o["robot"])
            assert reward[i] == r and terminated[i] == te and truncated[i] == tr


def test_array_actions_autoreset_and_errors(empty_room):
    venv = socnav.VectorEnv(empty_room, 2, render=False)
    venv.reset()
    finished = None
    for _ in range(40):
        obs, reward, terminated, truncated, info = venv.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
        if terminated[0]:
            finished = (obs, reward, info)
            break
    assert finished is not None
    obs, reward, info = finished
    assert reward[0] == 1.0 and info["final_outcome"][0] == "success"
    assert info["final_outcome"][1] is None and info["final_metrics"][0]["success"] == 1.0
    assert obs["t"][0] == 0.0 and obs["t"][1] > 0  # env 0 already reset, env 1 goes on
    with pytest.raises(ValueError, match="expected 2 actions"):
        venv.step([(0.0, 0.0)])
    with pytest.raises(ValueError, match="does not parse"):
        venv.step(["fly away", (0.0, 0.0)])


def test_vector_env_throughput_reported(frontal):
    """Not a threshold (the machine is shared): prints steps/s of VectorEnv against Env."""
    n, steps = 4, 10
    env = socnav.Env(frontal, camera=CAM)
    env.reset()
    t0 = time.perf_counter()
    for _ in range(steps * n):
        _, _, te, tr, _ = env.step((0.3, 0.0))
        if te or tr:
            env.reset()
    single = steps * n / (time.perf_counter() - t0)
    venv = socnav.VectorEnv(frontal, n, camera=CAM)
    venv.reset()
    t0 = time.perf_counter()
    for _ in range(steps):
        venv.step(np.full((n, 2), [0.3, 0.0]))
    vector = steps * n / (time.perf_counter() - t0)
    print(f"\nEnv {single:.0f} steps/s, VectorEnv(n={n}) {vector:.0f} env-steps/s")
    assert vector > 0 and single > 0
