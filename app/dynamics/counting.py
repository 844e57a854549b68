"""A float-like scalar that counts the arithmetic done with it (for :mod:`.opcounts`).

``+``/``−`` count as additions, ``*`` as multiplications, ``/`` as divisions; unary minus is free;
``cos``/``sin`` (which numpy calls on object arrays) count as ``trig``. Object arrays of
:class:`Counted` go through numpy's own loops, so ``A @ B`` of two 4×4 costs 64 mul and 48 add.

>>> t = Tally()
>>> x = Counted(2.0, t)
>>> float(3.0 - x * 4.0 + (-x)), (t.mul, t.add)
(-7.0, (1, 2))
>>> A = counted_array(np.eye(2), t)
>>> values(A @ A).tolist(), (t.mul, t.add)  # 2×2 product: 8 mul, 4 add more
([[1.0, 0.0], [0.0, 1.0]], (9, 6))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Tally:
    """Operations counted during one run."""

    mul: int = 0
    add: int = 0
    div: int = 0
    trig: int = 0

    def as_dict(self) -> dict[str, int]:
        return {"mul": self.mul, "add": self.add}


class Counted:
    """A float that counts the arithmetic done with it in its :class:`Tally` (one tally per run, so
    runs in different threads do not mix). ``+``/``−`` count as additions, ``*`` as multiplications,
    ``/`` as divisions; unary minus is free; ``cos``/``sin`` (called by numpy on object arrays)
    count as ``trig``."""

    __slots__ = ("t", "v")

    def __init__(self, v: float, t: Tally):
        self.v = float(v)
        self.t = t

    def __add__(self, o):
        self.t.add += 1
        return Counted(self.v + (o.v if isinstance(o, Counted) else o), self.t)

    __radd__ = __add__

    def __sub__(self, o):
        self.t.add += 1
        return Counted(self.v - (o.v if isinstance(o, Counted) else o), self.t)

    def __rsub__(self, o):
        self.t.add += 1
        return Counted(o - self.v, self.t)

    def __mul__(self, o):
        self.t.mul += 1
        return Counted(self.v * (o.v if isinstance(o, Counted) else o), self.t)

    __rmul__ = __mul__

    def __truediv__(self, o):
        self.t.div += 1
        return Counted(self.v / (o.v if isinstance(o, Counted) else o), self.t)

    def __rtruediv__(self, o):
        self.t.div += 1
        return Counted(o / self.v, self.t)

    def __neg__(self):
        return Counted(-self.v, self.t)

    def __pos__(self):
        return self

    def __float__(self) -> float:
        return self.v

    def cos(self):
        self.t.trig += 1
        return Counted(math.cos(self.v), self.t)

    def sin(self):
        self.t.trig += 1
        return Counted(math.sin(self.v), self.t)

    def __repr__(self) -> str:
        return f"Counted({self.v!r})"


def counted_array(a, t: Tally) -> np.ndarray:
    """A float array as an object array of :class:`Counted` (same shape)."""
    a = np.asarray(a, dtype=float)
    out = np.empty(a.shape, dtype=object)
    flat = out.reshape(-1)
    for k, x in enumerate(a.reshape(-1)):
        flat[k] = Counted(x, t)
    return out


def values(a: np.ndarray) -> np.ndarray:
    """The float values of an object array of :class:`Counted` (floats pass through)."""
    return np.vectorize(float, otypes=[float])(a) if np.asarray(a).dtype == object else np.asarray(a)
