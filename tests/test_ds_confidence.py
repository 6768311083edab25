"""The confidence measure μ (paper Eq. 3) and the signed μ used for ranking."""
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from intent.ds import EvidenceError, Interval, confidence, signed_confidence

unit = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)


def eq3_as_printed(bel, pl):
    """The paper's Eq. 3 term by term, with 0·log 0 = 0: the reference."""
    nu = 1 + pl - bel

    def xlog2x(x):
        return 0.0 if x == 0 else x * math.log2(x)

    return 1 + xlog2x(pl / nu) + xlog2x((1 - bel) / nu)


def test_known_values():
    assert confidence(0.0, 1.0) == 0.0
    assert confidence(1.0, 1.0) == 1.0
    assert confidence(0.0, 0.0) == 1.0
    assert confidence(0.9, 1.0) == pytest.approx(0.5605, abs=5e-5)
    assert confidence(Interval(0.9, 1.0)) == confidence(0.9, 1.0)


def test_zero_whenever_bel_plus_pl_is_one():
    for bel in (0.0, 0.25, 0.375, 0.5):  # 1 - bel exact in binary floating point
        assert confidence(bel, 1.0 - bel) == 0.0
        assert signed_confidence(bel, 1.0 - bel) == 0.0
    for bel in (0.1, 0.3, 0.45):  # 1 - bel rounded: μ is of the order of the rounding
        assert confidence(bel, 1.0 - bel) < 1e-30


def test_signed_confidence_has_the_direction():
    assert signed_confidence(0.9, 1.0) == pytest.approx(0.5605, abs=5e-5)
    assert signed_confidence(0.0, 0.1) < 0 < signed_confidence(0.9, 1.0)
    assert signed_confidence(0.0, 0.0) == -1.0 and signed_confidence(1.0, 1.0) == 1.0
    # μ alone cannot tell certainly-true from certainly-false
    assert confidence(0.0, 0.0) == confidence(1.0, 1.0)


def test_bad_bounds_are_refused():
    with pytest.raises(EvidenceError):
        confidence(0.8, 0.2)
    with pytest.raises(EvidenceError):
        signed_confidence(float("nan"), 1.0)


@settings(max_examples=500, deadline=None, derandomize=True)
@given(unit, unit)
def test_matches_equation_3_as_printed(a, b):
    bel, pl = min(a, b), max(a, b)
    mu = confidence(bel, pl)
    assert 0.0 <= mu <= 1.0
    assert mu == pytest.approx(eq3_as_printed(bel, pl), abs=1e-12)


def q_of(bel, pl):
    return pl / (1 + pl - bel)


@settings(max_examples=500, deadline=None, derandomize=True)
@given(unit, unit, unit, unit)
def test_signed_confidence_orders_like_q(a, b, c, d):
    x = (min(a, b), max(a, b))
    y = (min(c, d), max(c, d))
    qx, qy = q_of(*x), q_of(*y)
    sx, sy = signed_confidence(*x), signed_confidence(*y)
    if qx < qy - 1e-12:
        assert sx <= sy
    if qx < qy - 1e-6:
        assert sx < sy


@settings(max_examples=300, deadline=None, derandomize=True)
@given(unit, unit)
def test_with_pl_one_signed_confidence_orders_like_bel(a, b):
    if a < b:
        assert signed_confidence(a, 1.0) <= signed_confidence(b, 1.0)
    if a < b - 1e-9:
        assert signed_confidence(a, 1.0) < signed_confidence(b, 1.0)
