"""The ALE/Pong-v5 wrapper: the same grey frames and moves as tinyrl's Pong (needs ale-py)."""

import numpy as np
import pytest

from tinyrl.envs.atari import preprocess_atari_frame

ale_py = pytest.importorskip("ale_py", reason='ale-py (Atari Pong): pip install ".[atari]"')


def test_atari_pong_gives_tinyrls_frames_and_moves():
    from tinyrl.envs.atari import make_atari_pong

    env = make_atari_pong()
    obs, _ = env.reset(seed=0)
    assert obs.shape == (80, 80) and obs.dtype == np.float32
    assert set(np.unique(obs)) <= {0.0, 1.0}
    frames = [obs]
    for _ in range(30):  # move the agent's paddle up: only its (right) side changes at first
        obs, reward, terminated, truncated, _ = env.step(0)
        frames.append(obs)
    assert frames[-1][:, 70:73].sum() > 0  # the green paddle is drawn on the right
    moved = np.abs(frames[-1] - frames[0])
    assert moved[:, 70:73].sum() > 0
    with pytest.raises(ValueError, match="action"):
        env.step(3)
    small = make_atari_pong(frame_shape=(40, 40))
    assert small.reset(seed=0)[0].shape == (40, 40)
    with pytest.raises(ValueError, match="frame_shape"):
        make_atari_pong(frame_shape=(30, 30))


def test_preprocessing_drops_the_background():
    frame = np.zeros((210, 160, 3), dtype=np.uint8)
    frame[..., 0] = 144  # the court's colour
    frame[100:104, 80:82] = 236  # a ball
    out = preprocess_atari_frame(frame)
    assert out.sum() == 2 and out[(101 - 35) // 2, 40] == 1  # rows 35, 37, ... are kept
    with pytest.raises(ValueError, match="frame: expected an Atari frame"):
        preprocess_atari_frame(np.zeros((80, 80)))
