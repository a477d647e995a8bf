"""Spaces with the interface of ``gymnasium.spaces`` (Box, Discrete, Dict), for a machine without
Gymnasium: ``shape``, ``dtype``, ``contains(x)`` (also ``x in space``), ``seed(seed)`` and
``sample(mask=None, seed=None)``.

With Gymnasium importable, :func:`to_gymnasium` converts a space to its Gymnasium counterpart:
``Box(low, high, shape, dtype)`` to ``gymnasium.spaces.Box(low, high, shape, dtype)``,
``Discrete(n, start)`` to ``gymnasium.spaces.Discrete(n, start=start)`` and ``Dict`` to
``gymnasium.spaces.Dict`` of the converted members (same keys, same order).
"""

import numpy as np


class Space:
    """Base of the spaces: a shape, a dtype and a seeded generator."""

    def __init__(self, shape, dtype, seed=None):
        self.shape = None if shape is None else tuple(int(s) for s in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Reseeds the generator of sample() (numpy.random.default_rng); returns [seed]."""
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Box(Space):
    """Arrays of ``shape`` and ``dtype`` with every element in [low, high] (bounds broadcast)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        super().__init__(shape, dtype, seed)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()

    def contains(self, x):
        if not isinstance(x, np.ndarray) or x.shape != self.shape or x.dtype != self.dtype:
            return False
        return bool(np.all(x >= self.low) and np.all(x <= self.high))

    def sample(self, mask=None, seed=None):
        """A uniform draw within the bounds (unbounded sides: a normal, or an exponential beside a
        finite bound), as gymnasium.spaces.Box samples."""
        if mask is not None:
            raise ValueError("Box.sample takes no mask")
        if seed is not None:
            self.seed(seed)
        low = self.low.astype(np.float64)
        high = self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        both = np.isfinite(low) & np.isfinite(high)
        lower = np.isfinite(low) & ~np.isfinite(high)
        upper = ~np.isfinite(low) & np.isfinite(high)
        neither = ~np.isfinite(low) & ~np.isfinite(high)
        out[both] = self.np_random.uniform(low[both], high[both] + (0 if self.dtype.kind == "f" else 1))
        out[lower] = low[lower] + self.np_random.exponential(size=int(lower.sum()))
        out[upper] = high[upper] - self.np_random.exponential(size=int(upper.sum()))
        out[neither] = self.np_random.normal(size=int(neither.sum()))
        if self.dtype.kind != "f":
            out = np.clip(np.floor(out), low, high)
        return out.astype(self.dtype)

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Discrete(Space):
    """The integers start, ..., start + n - 1 (an action index of Env)."""

    def __init__(self, n, start=0, seed=None):
        super().__init__((), np.int64, seed)
        self.n = int(n)
        self.start = int(start)

    def contains(self, x):
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, np.ndarray):
            if x.shape != () or x.dtype.kind not in "iu":
                return False
            x = int(x)
        elif isinstance(x, (int, np.integer)):
            x = int(x)
        else:
            return False
        return self.start <= x < self.start + self.n

    def sample(self, mask=None, seed=None):
        """A uniform draw; with ``mask`` (n values, 1 allowed and 0 not, e.g. the observation's
        action_mask) a uniform draw among the allowed ones (``start`` when none is)."""
        if seed is not None:
            self.seed(seed)
        if mask is None:
            return self.start + int(self.np_random.integers(self.n))
        mask = np.asarray(mask)
        if mask.shape != (self.n,):
            raise ValueError(f"mask: expected shape ({self.n},), got {mask.shape}")
        allowed = np.flatnonzero(mask)
        if allowed.size == 0:
            return self.start
        return self.start + int(self.np_random.choice(allowed))

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


class Dict(Space):
    """A dict of spaces: observations are dicts with exactly those keys, each in its space."""

    def __init__(self, spaces, seed=None):
        super().__init__(None, None, seed)
        self.spaces = dict(spaces)

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def items(self):
        return self.spaces.items()

    def seed(self, seed=None):
        """Reseeds every member: member i from the i-th integer drawn by a generator seeded with ``seed``."""
        super().seed(seed)
        seeds = self.np_random.integers(2**32, size=len(self.spaces))
        for s, member in zip(seeds, self.spaces.values()):
            member.seed(int(s))
        return [seed]

    def contains(self, x):
        if not isinstance(x, dict) or set(x.keys()) != set(self.spaces.keys()):
            return False
        return all(space.contains(x[key]) for key, space in self.spaces.items())

    def sample(self, mask=None, seed=None):
        if seed is not None:
            self.seed(seed)
        return {key: space.sample() for key, space in self.spaces.items()}

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {v!r}" for k, v in self.spaces.items()) + ")"


def to_gymnasium(space):
    """The Gymnasium space of ``space`` (needs the gymnasium package; ImportError without it)."""
    import gymnasium.spaces as gs

    if isinstance(space, Box):
        return gs.Box(low=space.low, high=space.high, shape=space.shape, dtype=space.dtype)
    if isinstance(space, Discrete):
        return gs.Discrete(space.n, start=space.start)
    if isinstance(space, Dict):
        return gs.Dict({key: to_gymnasium(member) for key, member in space.items()})
    raise TypeError(f"no Gymnasium counterpart for {type(space).__name__}")
