"""Dempster–Shafer math for the intention reasoning (SPEC §7, §8).

* :mod:`intent.ds.interval` — :class:`Interval` on binary frames with ⊗ ``&``, ⊕ ``|``,
  ¬ ``~``, :func:`modus_ponens` (material, renormalised, conditional) and
  :func:`from_probability` (point or discounted by a reliability);
* :mod:`intent.ds.confidence` — the paper's confidence measure μ (Eq. 3) and the signed μ
  candidates are ranked by.

Pure Python: imports nothing from ProbLog, torch or MuJoCo.
"""
from intent.ds.confidence import confidence, direction, signed_confidence
from intent.ds.errors import EvidenceError
from intent.ds.interval import (MODUS_PONENS_FORMS, Interval, conjunction, disjunction,
                                from_probability, modus_ponens)

__all__ = [
    "Interval", "modus_ponens", "MODUS_PONENS_FORMS", "from_probability", "conjunction",
    "disjunction", "confidence", "signed_confidence", "direction", "EvidenceError",
]
