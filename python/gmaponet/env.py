"""The training environment of ``gmaponet train`` with the Gymnasium interface."""

import numpy as np

from . import _gmaponet, spaces


class Env(_gmaponet._Env):
    """The environment ``gmaponet train`` trains in, with the Gymnasium interface.

    Keywords are the train command's options (all but ``out`` and ``resume``), dashes as
    underscores, read by the command's own parser with its defaults and checks: ``env``
    ("paper-2d", "paper-3d", "paper-flight-coarse" or "procedural"), ``size`` ((W, H) or (W, H, D),
    or "16x16x4"), ``density``, ``moving``, ``closed_loop`` with ``deviation``, ``noncooperative``,
    ``sensing_radius_cells`` and ``prediction`` ("cv", "intent" or "safe"), ``observation``
    ("full" or "paper"), ``window``, ``window_z``, ``connectivity``, ``max_steps``, ``no_hover``,
    ``seed``, the method's options (``algo``, ``method``, ``encoder``, ``grpo``, ``discount``, ...:
    the shaping's discount is the method's, as in the trainer) and the recording's (``episodes``,
    ``checkpoint_every``, ...: only checked). None keeps a default. An unknown keyword, a value of
    the wrong kind or a bad value raises :class:`gmaponet.InputError` (a ValueError) naming the
    option, with the command's message.

    Seeding: after ``reset(seed=s)`` episode k (k = 0, 1, ... for the following resets) is the map
    the trainer run with ``--seed s`` draws for its episode k (its training map stream); the
    observations and rewards are those the trainer records. ``reset(options={"episode": k})``
    starts episode k directly, ``options={"stream": "evaluation"}`` draws from the evaluation maps
    (disjoint from the training maps, those of ``gmaponet eval`` and the summary's greedy episodes).

    Observations are dicts of fresh arrays: ``nodes`` (node_count x NODE_FEATURES float32, the
    window's cells), ``valid`` (node_count float32, 1 inside the map), ``global``
    (GLOBAL_FEATURES float32) and ``action_mask`` (action_count uint8, 1 where the move is
    statically legal). Actions are indices into ``actions`` (moves (dx, dy, dz)). ``terminated``:
    the goal or a collision; ``truncated``: the step limit. ``info``: ``event`` (none, goal,
    static_collision, left_map, mover_collision, step_limit) and ``steps``.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, env="paper-2d", **options):
        super().__init__(dict(options, env=env))
        n, a = self.node_count, self.action_count
        self.observation_space = spaces.Dict({
            "nodes": spaces.Box(-np.inf, np.inf, (n, _gmaponet.NODE_FEATURES), np.float32),
            "valid": spaces.Box(0.0, 1.0, (n,), np.float32),
            "global": spaces.Box(-np.inf, np.inf, (_gmaponet.GLOBAL_FEATURES,), np.float32),
            "action_mask": spaces.Box(0, 1, (a,), np.uint8),
        })
        self.action_space = spaces.Discrete(a)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (obs, info), info holding ``episode``, ``seed`` and ``stream``."""
        options = dict(options or {})
        episode = options.pop("episode", None)
        stream = options.pop("stream", "training")
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)} (episode, stream)")
        if stream not in ("training", "evaluation"):
            raise ValueError(f"reset: options['stream'] must be training or evaluation, got {stream!r}")
        if seed is not None:
            self.action_space.seed(seed)
            self.observation_space.seed(seed)
        return self._reset(seed, episode, stream == "evaluation")

    def close(self):
        """Nothing to release (the Gymnasium interface)."""

    def __repr__(self):
        return f"<gmaponet.Env {self.description}, {self.action_count} actions>"


def trainer_replay(actions, episode=0, env="paper-2d", **options):
    """The C++ trainer replaying ``actions`` on its training episode ``episode`` (built with the
    same keywords as :class:`Env`): a dict of the observations it records (``nodes``, ``valid``,
    ``global``, ``action_mask``, one row per step and one after the last), its float32 ``rewards``
    and the ``end`` event. A check that Env runs the trainer's episodes."""
    return _gmaponet.trainer_replay(dict(options, env=env), int(episode), [int(a) for a in actions])
