"""socnav: closed-loop social-navigation simulator, from Python (docs/python.md).

The work happens in the C++ core (the compiled ``_socnav`` module). This file only dresses its
results for Python: Gymnasium classes and spaces when ``gymnasium`` is importable, pandas
DataFrames when ``pandas`` is, plain dicts otherwise.
"""
import os as _os

from ._socnav import (Model, Scenario, __version__, load_scenario, parse_action,  # noqa: F401
                      policy_names, scenarios)
from . import _socnav

try:  # optional: Gymnasium base classes and spaces
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
except ImportError:  # pragma: no cover - Debian 12 has no gymnasium package
    _gym = None
    _spaces = None

try:  # optional: DataFrames from results()
    import pandas as _pd
except ImportError:  # pragma: no cover
    _pd = None

__all__ = ["Env", "VectorEnv", "Model", "Scenario", "Results", "load_scenario", "scenarios",
           "sweep", "results", "parse_action", "policy_names"]


def _space(desc):
    """A C++ space description (dict) as a gymnasium space, or the dict when gymnasium is absent."""
    if _spaces is None:
        return desc
    if "type" not in desc:
        return _spaces.Dict({k: _space(v) for k, v in desc.items()})
    import numpy as np
    shape = tuple(desc["shape"])
    if -1 in shape:  # variable number of people: a sequence of fixed-size rows
        row = _spaces.Box(-np.inf, np.inf, shape=shape[1:], dtype=np.float64)
        return _spaces.Sequence(row, stack=True)
    return _spaces.Box(np.asarray(desc["low"], dtype=desc["dtype"]) if shape else desc["low"],
                       np.asarray(desc["high"], dtype=desc["dtype"]) if shape else desc["high"],
                       shape=shape, dtype=desc["dtype"])


_EnvBase = _gym.Env if _gym is not None else object


class Env(_EnvBase):
    """One episode at a time, Gymnasium's API: ``obs, info = reset(seed=None)``,
    ``obs, reward, terminated, truncated, info = step(action)``.

    ``action``: an answer sentence ("The robot should turn left at a slow speed."), an action
    dict ``{"maneuver": "turn_left", "speed": "slow"}`` (planned and tracked like every policy's
    action) or ``(v, w)`` in m/s and rad/s (sent to the robot directly). One step lasts one
    decision period of the scenario. See docs/python.md for the observation and reward.
    """

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, scenario, seed=0, render=True, camera=None, max_time=0.0, planner="ompl",
                 reward=None, render_mode="rgb_array"):
        self._env = _socnav._Env(scenario, seed=seed, render=render, camera=camera,
                                 max_time=max_time, planner=planner, reward=reward)
        desc = self._env.spaces()
        self.space_description = desc
        self.observation_space = _space(desc["observation"])
        act = desc["action"]
        self.action_space = _space({k: act[k] for k in ("type", "low", "high", "shape", "dtype")})
        self.action_language = {"maneuvers": act["maneuvers"], "speeds": act["speeds"]}
        self.render_mode = render_mode

    @property
    def scenario(self):
        return self._env.scenario

    def reset(self, *, seed=None, options=None):
        return self._env.reset(seed)

    def step(self, action):
        return self._env.step(action)

    def render(self, size=384, extent=16.0):
        """The top-down view (map, people, robot, plan, last answer) as HxWx3 uint8."""
        return self._env.render_topdown(size, extent)

    def camera_images(self):
        """The current camera view on request: ``{"image": HxWx3 uint8 (the observed frame),
        "depth": HxW float32 (m along the optical axis, inf where nothing is hit), "ids": HxW
        uint16 (0 background, 1 + person id for people)}``. Draws the frame once more."""
        return self._env.camera_images()

    def trajectory_csv(self):
        return self._env.trajectory_csv()

    def close(self):
        self._env = None


class VectorEnv:
    """``n`` environments stepped together on C++ threads (the GIL released): ``step(actions)``
    takes n actions (or an (n, 2) array of (v, w)) and returns batched arrays. Environment i runs
    ``scenarios[i % len(scenarios)]`` with seed ``seed + i``; a finished one resets itself in the
    same step (its last outcome and metrics in ``info["final_outcome"]``/``["final_metrics"]``).
    """

    def __init__(self, scenarios, n, seed=0, render=True, camera=None, max_time=0.0,
                 planner="ompl", reward=None, threads=0):
        if isinstance(scenarios, (str, _os.PathLike, Scenario)):
            scenarios = [scenarios]
        self._env = _socnav._VectorEnv(list(scenarios), n, seed=seed, render=render,
                                       camera=camera, max_time=max_time, planner=planner,
                                       reward=reward, threads=threads)
        self.num_envs = self._env.num_envs

    def reset(self, *, seed=None, options=None):
        return self._env.reset(seed)

    def step(self, actions):
        return self._env.step(actions)

    def close(self):
        self._env = None


def sweep(suite, policies=None, jobs=1, out="out/sweep", baselines=True, seeds=None, render=True,
          resume=False, max_time=0.0, metrics_profile="socnav", planner="ompl"):
    """Runs a suite (socnav/suite@1 YAML) with Python policies ``{"name": fn}`` beside (or, with
    ``baselines=False``, instead of) the suite's own, into ``out/results.sqlite``, exactly as
    ``socnav sweep`` does; ``fn(obs) -> action`` sees the observation dict of ``Env``. ``seeds``
    (an int) replaces the suite's seeds by 0..seeds-1. Returns the sweep summary (dict)."""
    return _socnav._sweep(_os.fspath(suite), dict(policies or {}), jobs, _os.fspath(out),
                          baselines, seeds, render, resume, max_time, metrics_profile, planner)


class Results:
    """A results database read back: ``episodes`` (one row per episode), ``metrics`` (wide: one
    column per metric), ``meta``. DataFrames when pandas is importable, else dicts of columns."""

    def __init__(self, raw):
        self.meta = raw["meta"]
        self.source = raw["source"]
        self.metric_names = raw["metric_names"]
        if _pd is not None:
            self.episodes = _pd.DataFrame(raw["episodes"])
            self.metrics = _pd.DataFrame(raw["metrics"])
        else:
            self.episodes = raw["episodes"]
            self.metrics = raw["metrics"]

    def __repr__(self):
        n = len(self.episodes["index"])
        return f"<socnav.Results {n} episodes, {len(self.metric_names)} metrics from {self.source}>"


def results(dir):
    """Reads DIR/results.sqlite (or the file itself) through the C++ reader."""
    return Results(_socnav._results(_os.fspath(dir)))


if _gym is not None:  # pragma: no cover - not installable on Debian 12
    try:
        _gym.register(id="socnav/Env-v0", entry_point="socnav:Env")
    except Exception:
        pass
