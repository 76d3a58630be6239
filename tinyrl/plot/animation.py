"""Episode animations from ``env.render()`` frames, small enough to keep in a notebook.

Three steps, each usable on its own:

1. :func:`record_episode` runs one episode of a policy in an env made with
   ``render_mode="rgb_array"`` and keeps every frame;
2. :func:`animate` turns frames into a ``matplotlib.animation.FuncAnimation``, and
   :func:`show_animation` into an inline JavaScript player for Jupyter
   (``anim.to_jshtml()``: PNG frames embedded in the page, no ffmpeg needed);
3. :func:`frame_strip` draws a few frames side by side ("small multiples"): a static figure
   that also prints on paper and saves as one PNG.

Embedded animations grow with frames x pixels, so :func:`animate` keeps at most
`max_frames` evenly spaced frames at a small size by default (about 1-2 MB for 100 frames).
"""

import re

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation as mpl_animation

from tinyrl.agents.training import as_policy  # agent or callable -> (obs -> action)

__all__ = ["Episode", "record_episode", "animate", "show_animation", "frame_strip"]


class Episode:
    """The frames and rewards of one recorded episode.

    Attributes
    ----------
    frames : ndarray of uint8, shape (T + 1, H, W, 3)
        ``env.render()`` after reset and after each of the T steps.
    rewards : ndarray of shape (T,)
    terminated, truncated : bool
        How the episode ended (both False if `max_steps` stopped it).
    """

    def __init__(self, frames, rewards, terminated, truncated):
        self.frames = frames
        self.rewards = rewards
        self.terminated = terminated
        self.truncated = truncated

    @property
    def total_reward(self):
        """The undiscounted return sum_t r_t of the episode."""
        return float(self.rewards.sum())

    def __len__(self):
        return len(self.rewards)

    def __repr__(self):
        return (
            f"Episode(steps={len(self)}, return={self.total_reward:g}, "
            f"terminated={self.terminated}, truncated={self.truncated})"
        )


def record_episode(env, policy, *, seed=0, max_steps=1000):
    """Run one episode of `policy` in `env` and keep every rendered frame.

    Parameters
    ----------
    env : Env
        Made with ``render_mode="rgb_array"`` (tinyrl's or gymnasium's).
    policy : agent or callable
        An agent (its greedy ``act(obs, explore=False)`` is used) or a function obs -> action.
    seed : int or None
        Passed to ``env.reset(seed=seed)``.
    max_steps : int
        Stop after this many steps even if the episode has not ended.

    Returns
    -------
    Episode
    """
    mode = getattr(env, "render_mode", None)
    if mode != "rgb_array":
        raise ValueError(
            f"env must be made with render_mode='rgb_array' to record frames, "
            f"got render_mode={mode!r}"
        )
    act = as_policy(policy)
    obs, _ = env.reset(seed=seed)
    frames, rewards = [env.render()], []
    terminated = truncated = False
    for _ in range(int(max_steps)):  # a loop over the time steps of ONE episode
        obs, reward, terminated, truncated, _ = env.step(act(obs))
        frames.append(env.render())
        rewards.append(reward)
        if terminated or truncated:
            break
    return Episode(
        np.stack(frames), np.asarray(rewards, dtype=float), bool(terminated), bool(truncated)
    )


def _frames(frames):
    frames = frames.frames if isinstance(frames, Episode) else np.asarray(frames)
    if frames.ndim != 4 or frames.shape[-1] not in (3, 4) or len(frames) == 0:
        raise ValueError(f"frames must have shape (T, H, W, 3) with T >= 1, got {frames.shape}")
    return frames


def _evenly_spaced(n_total, n):
    """Indices of at most `n` frames spread over 0..n_total-1, first and last included."""
    return np.unique(np.linspace(0, n_total - 1, min(n, n_total)).round().astype(int))


def animate(frames, *, fps=30, max_frames=100, width=3.0, dpi=72, title=None):
    """A matplotlib animation of rgb frames.

    Parameters
    ----------
    frames : Episode or ndarray of shape (T, H, W, 3)
    fps : float
        Playback speed of the recorded frames (CartPole's own is 50).
    max_frames : int
        Keep at most this many evenly spaced frames (the interval grows to keep real time).
    width : float
        Figure width in inches; the height follows the frames' aspect ratio.
    dpi : int
    title : str, optional
        Shown above the frames, followed by "step t".

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Its figure is closed, so a notebook shows only the player, not a stray still.
    """
    frames = _frames(frames)
    keep = _evenly_spaced(len(frames), int(max_frames))
    height = width * frames.shape[1] / frames.shape[2]
    fig, ax = plt.subplots(figsize=(width, height + 0.3), dpi=dpi)
    ax.set_axis_off()
    image = ax.imshow(frames[keep[0]])
    label = ax.set_title("", fontsize=9)

    def draw(t):
        image.set_data(frames[t])
        label.set_text(f"{title + ': ' if title else ''}step {t}")
        return image, label

    interval = 1000.0 / fps * (len(frames) / len(keep))  # ms per shown frame
    anim = mpl_animation.FuncAnimation(fig, draw, frames=keep, interval=interval, blit=False)
    plt.close(fig)
    return anim


# matplotlib's player draws its buttons with Font Awesome icons loaded from a CDN, which
# leaves them blank offline (a classroom, a saved notebook, the course website): the same
# buttons as plain Unicode glyphs need nothing from the network.
_PLAYER_GLYPHS = {  # only the triangles of Geometric Shapes: every font has them
    "fa fa-minus": "&minus;",
    "fa fa-fast-backward": "|&#x25C0;&#x25C0;",
    "fa fa-step-backward": "|&#x25C0;",
    "fa fa-play fa-flip-horizontal": "&#x25C0;",
    "fa fa-pause": "||",
    "fa fa-play": "&#x25B6;",
    "fa fa-step-forward": "&#x25B6;|",
    "fa fa-fast-forward": "&#x25B6;&#x25B6;|",
    "fa fa-plus": "+",
}


def offline_player(html: str) -> str:
    """matplotlib's ``to_jshtml`` player with no link to a CDN: icons become Unicode glyphs."""
    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*font-awesome[^"]*">', "", html)
    return re.sub(
        r'<i class="(fa [^"]*)"></i>', lambda m: _PLAYER_GLYPHS.get(m.group(1), "?"), html
    )


def show_animation(frames, **kwargs):
    """An inline player for Jupyter: ``IPython.display.HTML(animate(...).to_jshtml())``.

    Parameters
    ----------
    frames : Episode or ndarray of shape (T, H, W, 3)
    **kwargs
        Passed on to :func:`animate`.

    Returns
    -------
    IPython.display.HTML, or the HTML string when IPython is not installed
    """
    html = offline_player(animate(frames, **kwargs).to_jshtml(default_mode="once"))
    try:
        from IPython.display import HTML
    except ImportError:
        return html
    return HTML(html)


def frame_strip(frames, *, n=6, width=1.6, title=None):
    """Small multiples: `n` evenly spaced frames of an episode side by side.

    Parameters
    ----------
    frames : Episode or ndarray of shape (T, H, W, 3)
    n : int
        How many frames (the first and the last are always among them).
    width : float
        Width in inches of each frame.
    title : str, optional

    Returns
    -------
    fig : matplotlib Figure
    """
    frames = _frames(frames)
    keep = _evenly_spaced(len(frames), int(n))
    height = width * frames.shape[1] / frames.shape[2]
    fig, axes = plt.subplots(1, len(keep), figsize=(width * len(keep), height + 0.5), squeeze=False)
    for ax, t in zip(axes[0], keep):  # at most n panels
        ax.imshow(frames[t])
        ax.set_title(f"step {t}", fontsize=9)
        ax.set_axis_off()
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
