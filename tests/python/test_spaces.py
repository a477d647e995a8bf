"""The duck-typed spaces: shape, dtype, contains and seeded sampling as gymnasium.spaces has
them, and the stated conversion to Gymnasium (checked against a stand-in module recording what
it is given, since Gymnasium is not installed here; and against the real one when it is)."""

import sys
import types

import numpy as np
import pytest

from gmaponet import spaces


def test_box():
    b = spaces.Box(-1.0, 2.0, (3, 2), np.float32)
    assert b.shape == (3, 2) and b.dtype == np.float32
    x = b.sample(seed=4)
    assert b.contains(x) and x in b and x.dtype == np.float32
    assert np.array_equal(x, b.sample(seed=4)) and not np.array_equal(x, b.sample())
    assert not b.contains(x.astype(np.float64)) and not b.contains(x[:2]) and not b.contains(x + 3)
    u = spaces.Box(0, 1, (4,), np.uint8)
    assert u.contains(np.array([0, 1, 1, 0], np.uint8)) and not u.contains(np.array([0, 2, 1, 0], np.uint8))
    assert all(u.contains(u.sample()) for _ in range(20))
    inf = spaces.Box(-np.inf, np.inf, (5,), np.float32)
    assert inf.contains(inf.sample()) and not inf.contains(np.full(5, np.nan, np.float32))


def test_discrete():
    d = spaces.Discrete(5)
    assert d.shape == () and d.dtype == np.int64
    assert d.contains(0) and d.contains(np.int64(4)) and not d.contains(5) and not d.contains(-1)
    assert not d.contains(1.0) and not d.contains(True)
    draws = [d.sample(seed=9)] + [d.sample() for _ in range(200)]
    assert set(draws) == set(range(5)) and draws[0] == d.sample(seed=9)
    assert {d.sample(mask=np.array([0, 1, 0, 1, 0], np.uint8)) for _ in range(100)} == {1, 3}
    assert d.sample(mask=np.zeros(5, np.uint8)) == 0
    with pytest.raises(ValueError):
        d.sample(mask=np.ones(4, np.uint8))
    assert spaces.Discrete(3, start=2).contains(4) and not spaces.Discrete(3, start=2).contains(1)


def test_dict():
    s = spaces.Dict({"a": spaces.Box(0, 1, (2,), np.float32), "b": spaces.Discrete(3)})
    x = s.sample(seed=1)
    assert s.contains(x) and set(x) == {"a", "b"}
    assert x["b"] == s.sample(seed=1)["b"] and np.array_equal(x["a"], s.sample(seed=1)["a"])
    assert not s.contains({"a": x["a"]}) and not s.contains({"a": x["a"], "b": 7}) and not s.contains([1])


def test_conversion_to_gymnasium(monkeypatch):
    made = []

    class Recorder:
        def __init__(self, *args, **kwargs):
            made.append((type(self).__name__, args, kwargs))

    fake = types.ModuleType("gymnasium")
    fake.spaces = types.ModuleType("gymnasium.spaces")
    for name in ("Box", "Discrete", "Dict"):
        setattr(fake.spaces, name, type(name, (Recorder,), {}))
    monkeypatch.setitem(sys.modules, "gymnasium", fake)
    monkeypatch.setitem(sys.modules, "gymnasium.spaces", fake.spaces)
    box = spaces.Box(-1, 1, (2,), np.float32)
    out = spaces.to_gymnasium(spaces.Dict({"x": box, "a": spaces.Discrete(4, start=1)}))
    assert type(out).__name__ == "Dict"
    kinds = [m[0] for m in made]
    assert kinds == ["Box", "Discrete", "Dict"]
    _, _, kw = made[0]
    assert kw["shape"] == (2,) and kw["dtype"] == np.float32 and np.array_equal(kw["low"], [-1, -1])
    assert made[1][1] == (4,) and made[1][2] == {"start": 1}
    assert list(made[2][1][0].keys()) == ["x", "a"]
    with pytest.raises(TypeError):
        spaces.to_gymnasium(object())


def test_conversion_with_the_real_gymnasium():
    gym = pytest.importorskip("gymnasium")
    import gmaponet

    env = gmaponet.Env(env="paper-2d")
    space = spaces.to_gymnasium(env.observation_space)
    obs, _ = env.reset(seed=1)
    assert isinstance(space, gym.spaces.Dict) and space.contains(obs)
