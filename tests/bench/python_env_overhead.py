#!/usr/bin/env python3
"""Env.step overhead against the same episode in C++ (issue 17: at most 10%).

Runs `socnav run --policy goal-straight` (no rendering) N times, then replays its decisions as
sentences through socnav.Env(render=False) N times (the same episode, byte for byte), and prints
the median and best wall times and their ratios (median of N runs is the figure to report). Usage, from the source tree after the build:
  PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_env_overhead.py [SCENARIO] [N]
"""
import json
import statistics
import subprocess
import sys
import tempfile
import time

import socnav

scenario = sys.argv[1] if len(sys.argv) > 1 else "scenarios/canonical/crowd_navigation.yaml"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
cpp = []
for _ in range(n):
    out = tempfile.mkdtemp()
    subprocess.run(["build/socnav", "run", scenario, "--policy", "goal-straight", "--seed", "0",
                    "--out", out], check=True, capture_output=True)
    ep = json.load(open(out + "/episode.json"))
    cpp.append(ep["timings"]["wall_ms"])
texts = [d["text"] for d in ep["decisions"]]
sc = socnav.load_scenario(scenario)
py = []
for _ in range(n):
    env = socnav.Env(sc, seed=0, render=False)
    t0 = time.perf_counter()
    env.reset()
    for text in texts:
        _, _, terminated, truncated, _ = env.step(text)
        if terminated or truncated:
            break
    py.append((time.perf_counter() - t0) * 1000)
print(json.dumps({"scenario": scenario, "decisions": len(texts), "runs": n,
                  "cpp_median_ms": statistics.median(cpp), "python_median_ms": statistics.median(py),
                  "median_ratio": statistics.median(py) / statistics.median(cpp),
                  "cpp_best_ms": min(cpp), "python_best_ms": min(py), "best_ratio": min(py) / min(cpp)}))
