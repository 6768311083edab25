"""Candidates from engine marginals (SPEC §8 ``--mode``).

* :mod:`intent.reasoning.task` — the focus group's tasks ranked by their OT marginal
  (``--mode task``; the paper's E2 when the marginals carry the learned habits);
* :mod:`intent.reasoning.action` — part-action atoms ranked by their OA marginal, one atom
  per focused object (``--mode action``; the paper's E1 family);
* :mod:`intent.reasoning.fused` — fusion-rule candidates through the D-S layer
  (``--mode fused``).

Each ``rank(...)`` returns SPEC §8 candidate dicts, best first, ranks from 1; exact ties
are broken by the caller's seeded RNG (SPEC §6.2) or, without one, kept in rule-base order.
"""
