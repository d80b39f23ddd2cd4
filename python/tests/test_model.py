"""socnav.Model: the embedded E-SocialNav model answers about a frame from Env."""
import numpy as np
import pytest

import socnav


def test_model_answers_about_an_env_frame(frontal):
    model = socnav.Model()
    obs, _ = socnav.Env(frontal).reset()
    answer = model.ask(obs["image"], "What should the robot do?", max_tokens=24)
    assert isinstance(answer, str) and answer.strip()
    again = model.ask(obs["image"], "What should the robot do?", max_tokens=24)
    assert again == answer  # greedy decoding
    both = model.ask(obs["image"], ["What should the robot do?", "Why?"], max_tokens=16)
    assert isinstance(both, list) and len(both) == 2 and all(isinstance(a, str) for a in both)
    with pytest.raises(ValueError, match="HxWx3"):
        model.ask(np.zeros((4, 4), np.uint8), "What?")
