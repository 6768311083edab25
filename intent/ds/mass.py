r"""Mass functions on a finite frame, Bel/Pl/BetP, and Dempster's and Yager's combination.

A mass function (basic probability assignment) on a frame Θ gives each subset A ⊆ Θ a mass
m(A) ≥ 0 with m(∅) = 0 and Σ_A m(A) = 1; the sets with m(A) > 0 are its *focal* elements.

.. math::
   \mathrm{Bel}(A) = \sum_{B\subseteq A} m(B),\qquad
   \mathrm{Pl}(A) = \sum_{B\cap A\neq\emptyset} m(B) = 1-\mathrm{Bel}(\bar A),\qquad
   \mathrm{BetP}(x) = \sum_{A\ni x} \frac{m(A)}{|A|}.

Two independent bodies of evidence combine by the conjunctive rule,
:math:`m_\cap(C) = \sum_{A\cap B=C} m_1(A)\,m_2(B)`, whose mass on ∅ is the conflict K.
Dempster's rule renormalises, :math:`m_{12}(C) = m_\cap(C)/(1-K)` for C ≠ ∅; Yager's rule
keeps :math:`m_\cap` and moves K onto the frame (ignorance). K = 1 (no two focal elements
intersect) is total conflict: Dempster's rule is undefined there and raises
:class:`EvidenceError`.
"""
from __future__ import annotations

import math
from typing import Hashable, Iterable, Mapping

from intent.ds.errors import EvidenceError
from intent.ds.interval import TOLERANCE, Interval, check_unit


def _as_set(key, what: str = "a focal set") -> frozenset:
    # A bare string is an iterable of characters: almost always a mistake for a frame of
    # names ("knife" would become {'k','n','i','f','e'}), so it is refused, not guessed.
    if isinstance(key, (str, bytes)):
        raise EvidenceError(f"{what} must be an iterable of frame elements, got the string "
                            f"{key!r}; write ({key!r},) or frozenset({{{key!r}}})")
    try:
        return frozenset(key)
    except TypeError:
        raise EvidenceError(f"{what} must be an iterable of hashable frame elements, "
                            f"got {key!r}") from None


def _show(s: frozenset) -> str:
    return "{" + ", ".join(sorted(map(repr, s))) + "}"


class MassFunction:
    """A mass function on a finite frame.

    ``MassFunction({("a",): 0.6, ("a", "b"): 0.4}, frame=("a", "b", "c"))``: keys are
    iterables of frame elements (stored as frozensets), values their masses; the masses must
    lie in [0, 1] and sum to 1 (within rounding). Zero masses are dropped. ``frame`` defaults
    to the union of the focal elements.

    ``m[A]`` is the mass of A (0 for a non-focal set); ``m.focal()`` the focal sets;
    ``m.frame`` the frame; ``m.belief(A)``, ``m.plausibility(A)``, ``m.interval(A)``.
    """

    __slots__ = ("_masses", "_frame")

    def __init__(self, mapping: Mapping[Iterable[Hashable], float], frame=None):
        if isinstance(mapping, MassFunction):
            mapping = mapping._masses
        if not isinstance(mapping, Mapping):
            raise EvidenceError("a mass function is a mapping {focal set: mass}, got "
                                f"{type(mapping).__name__}")
        masses: dict[frozenset, float] = {}
        for key, value in mapping.items():
            focal = _as_set(key)
            mass = check_unit(value, f"mass of {_show(focal)}")
            if mass == 0.0:
                continue
            if not focal:
                raise EvidenceError(f"the empty set cannot carry mass (got {value!r}); "
                                    "use combine(..., rule='yager') to keep conflict as ignorance")
            masses[focal] = masses.get(focal, 0.0) + mass
        total = math.fsum(masses.values())
        if abs(total - 1.0) > TOLERANCE:
            raise EvidenceError(f"masses must sum to 1, got {total!r}")
        union = frozenset().union(*masses)
        if frame is None:
            frame_set = union
        else:
            frame_set = _as_set(frame, "the frame")
            outside = union - frame_set
            if outside:
                raise EvidenceError(f"focal elements mention {_show(outside)}, "
                                    f"not in the frame {_show(frame_set)}")
        self._masses = masses
        self._frame = frame_set

    # --- constructors -------------------------------------------------------------------
    @classmethod
    def vacuous(cls, frame) -> "MassFunction":
        """Total ignorance on ``frame``: m(Θ) = 1 (the neutral element of combination)."""
        frame = _as_set(frame, "the frame")
        if not frame:
            raise EvidenceError("the frame must not be empty")
        return cls({frame: 1.0}, frame)

    @classmethod
    def binary(cls, interval: Interval, true="x", false="¬x") -> "MassFunction":
        """The mass function of a belief interval on the binary frame {true, false}."""
        m_t, m_f, m_theta = interval.masses
        return cls({(true,): m_t, (false,): m_f, (true, false): m_theta}, (true, false))

    # --- access -------------------------------------------------------------------------
    @property
    def frame(self) -> frozenset:
        return self._frame

    def focal(self) -> frozenset:
        """The focal elements (sets of positive mass)."""
        return frozenset(self._masses)

    def items(self):
        """``(focal set, mass)`` pairs."""
        return self._masses.items()

    def __getitem__(self, key) -> float:
        return self._masses.get(_as_set(key), 0.0)

    def __iter__(self):
        return iter(self._masses)

    def __len__(self) -> int:
        return len(self._masses)

    def __eq__(self, other) -> bool:
        if not isinstance(other, MassFunction):
            return NotImplemented
        return self._frame == other._frame and self._masses == other._masses

    __hash__ = None  # mutable-looking value type: equality by content, not hashable

    def isclose(self, other: "MassFunction", tol: float = 1e-9) -> bool:
        """Same frame and every mass equal within ``tol``."""
        if self._frame != other._frame:
            return False
        keys = set(self._masses) | set(other._masses)
        return all(abs(self[k] - other[k]) <= tol for k in keys)

    def __repr__(self) -> str:
        body = ", ".join(f"{_show(k)}: {v:.6g}" for k, v in
                         sorted(self._masses.items(), key=lambda kv: (len(kv[0]), _show(kv[0]))))
        return f"MassFunction({{{body}}}, frame={_show(self._frame)})"

    # --- measures -----------------------------------------------------------------------
    def _subset_of_frame(self, a) -> frozenset:
        a = _as_set(a, "a proposition")
        outside = a - self._frame
        if outside:
            raise EvidenceError(f"{_show(outside)} not in the frame {_show(self._frame)}")
        return a

    def belief(self, a) -> float:
        """Bel(A) = Σ_{B ⊆ A} m(B)."""
        a = self._subset_of_frame(a)
        return min(1.0, math.fsum(m for b, m in self._masses.items() if b <= a))

    def plausibility(self, a) -> float:
        """Pl(A) = Σ_{B ∩ A ≠ ∅} m(B)."""
        a = self._subset_of_frame(a)
        return min(1.0, math.fsum(m for b, m in self._masses.items() if b & a))

    def interval(self, a) -> Interval:
        """[Bel(A), Pl(A)] as an :class:`Interval`."""
        return Interval(self.belief(a), self.plausibility(a))

    def pignistic(self) -> dict:
        """BetP: each focal mass shared equally among its elements; 0 for unreached elements."""
        out = {x: 0.0 for x in self._frame}
        for focal, m in self._masses.items():
            share = m / len(focal)
            for x in focal:
                out[x] += share
        return out


def belief(m: MassFunction, a) -> float:
    """Bel(A) = Σ_{B ⊆ A} m(B)."""
    return m.belief(a)


def plausibility(m: MassFunction, a) -> float:
    """Pl(A) = Σ_{B ∩ A ≠ ∅} m(B)."""
    return m.plausibility(a)


def pignistic(m: MassFunction) -> dict:
    """BetP(x) = Σ_{A ∋ x} m(A)/|A|, for every x of the frame."""
    return m.pignistic()


#: The combination rules :func:`combine` offers, the default first.
COMBINATION_RULES = ("dempster", "yager")


def combine(m1: MassFunction, m2: MassFunction, rule: str = "dempster"):
    """Combine two independent mass functions; returns ``(m12, K)`` with K the conflict.

    The result's frame is the union of the two frames. ``rule="dempster"`` renormalises by
    1 − K and raises :class:`EvidenceError` on total conflict (K = 1); ``rule="yager"``
    puts K on that frame instead (total conflict becomes total ignorance).
    """
    if not isinstance(m1, MassFunction) or not isinstance(m2, MassFunction):
        raise EvidenceError("combine takes two MassFunctions")
    if rule not in COMBINATION_RULES:
        raise EvidenceError(f"unknown combination rule {rule!r}; choose one of {COMBINATION_RULES}")
    frame = m1.frame | m2.frame
    joint: dict[frozenset, list[float]] = {}
    conflict_terms: list[float] = []
    for a, ma in m1.items():
        for b, mb in m2.items():
            c = a & b
            if c:
                joint.setdefault(c, []).append(ma * mb)
            else:
                conflict_terms.append(ma * mb)
    conflict = min(1.0, math.fsum(conflict_terms))
    sums = {c: math.fsum(terms) for c, terms in joint.items()}
    if rule == "dempster":
        # 1 - K as the sum of the non-conflicting products: exact where 1 - K would cancel
        keep = math.fsum(sums.values())
        if keep <= 0.0:
            raise EvidenceError("total conflict: the two mass functions share no focal "
                                "element (K = 1); Dempster's rule is undefined, try rule='yager'")
        return MassFunction({c: s / keep for c, s in sums.items()}, frame), conflict
    if conflict > 0.0:
        sums[frame] = sums.get(frame, 0.0) + conflict
    return MassFunction(sums, frame), conflict
