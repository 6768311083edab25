r"""The confidence measure μ of the paper's Eq. 3, and its signed form for ranking.

With :math:`\nu = 1 + \mathrm{Pl} - \mathrm{Bel}`,

.. math::
   \mu(\mathrm{Bel},\mathrm{Pl}) = 1 + \frac{\mathrm{Pl}}{\nu}\log_2\frac{\mathrm{Pl}}{\nu}
        + \frac{1-\mathrm{Bel}}{\nu}\log_2\frac{1-\mathrm{Bel}}{\nu}.

Since :math:`\mathrm{Pl}/\nu + (1-\mathrm{Bel})/\nu = 1`, this is :math:`\mu = 1 - H_2(q)`
with :math:`q = \mathrm{Pl}/\nu` and :math:`H_2` the binary entropy in bits (0·log 0 = 0):
μ = 0 when q = ½ (which is exactly Bel + Pl = 1, e.g. [0, 1]) and μ = 1 for [1, 1] and [0, 0].

We evaluate it through :math:`d = 2q - 1 = (\mathrm{Bel}+\mathrm{Pl}-1)/\nu \in [-1, 1]`:

.. math::
   \mu = \frac{(1+d)\ln(1+d) + (1-d)\ln(1-d)}{2\ln 2}
       = \frac{1}{\ln 2}\sum_{k\ge1}\frac{d^{2k}}{2k(2k-1)},

using the series for small |d|, where the closed form loses its digits to cancellation. That
keeps μ exactly 0 on Bel + Pl = 1 and strictly growing with |d| in floating point too.

μ has no direction (certainly false scores like certainly true), so candidates are ranked by
the signed μ, :math:`\operatorname{sign}(q - \tfrac12)\,\mu`, which orders like q; with Pl = 1
(the paper's rules) q = 1/(2 − Bel) and it orders like Bel.
"""
from __future__ import annotations

import math

from intent.ds.interval import Interval

_LN2 = math.log(2.0)
# Below this |d| the series is used: its terms shrink by d² <= 0.01 each.
_SERIES_BELOW = 0.1


def _bounds(bel, pl) -> tuple[float, float]:
    # Accept confidence(interval) as well as confidence(bel, pl); validate through Interval.
    if pl is None:
        if not isinstance(bel, Interval):
            raise TypeError("confidence(bel, pl) needs both bounds, or one Interval")
        return bel.bel, bel.pl
    interval = Interval(bel, pl)
    return interval.bel, interval.pl


def direction(bel, pl=None) -> float:
    r""":math:`d = 2q - 1 = (\mathrm{Bel}+\mathrm{Pl}-1)/(1+\mathrm{Pl}-\mathrm{Bel})`, in [−1, 1].

    Positive when the interval leans to true, negative when it leans to false.
    """
    bel, pl = _bounds(bel, pl)
    # bel - (1 - pl) rather than bel + pl - 1: exact when pl >= 0.5, so a tiny Bel against
    # Pl = 1 is not rounded away
    return (bel - (1.0 - pl)) / ((1.0 - bel) + pl)


def _mu_of_direction(d: float) -> float:
    a = abs(d)
    if a < _SERIES_BELOW:
        d2 = a * a
        term, total, k = d2, 0.0, 1
        while True:
            contribution = term / (2 * k * (2 * k - 1))
            total += contribution
            if contribution < 1e-18 * total or k > 40:
                break
            term *= d2
            k += 1
        return min(1.0, total / _LN2)
    # (1+a)ln(1+a) + (1-a)ln(1-a), with 0·ln 0 = 0 at a = 1
    plus = (1.0 + a) * math.log1p(a)
    minus = (1.0 - a) * math.log1p(-a) if a < 1.0 else 0.0
    return min(1.0, max(0.0, (plus + minus) / (2.0 * _LN2)))


def confidence(bel, pl=None) -> float:
    """μ(Bel, Pl) of the paper's Eq. 3, in [0, 1]; ``confidence(Interval)`` works too."""
    return _mu_of_direction(direction(bel, pl))


def signed_confidence(bel, pl=None) -> float:
    """sign(q − ½)·μ in [−1, 1]: the ranking key (orders like q = Pl/(1 + Pl − Bel))."""
    d = direction(bel, pl)
    mu = _mu_of_direction(d)
    return mu if d > 0 else (-mu if d < 0 else 0.0)
