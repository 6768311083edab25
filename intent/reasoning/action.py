"""Action candidates: part-action atoms ranked by their OA marginal (SPEC §8 ``--mode action``).

For one focused object a candidate is one atom ``action part(object)`` that the OA rules
afford on a detected part, scored by its marginal. For a group of objects a candidate is a
tuple of one atom per object (attention order) scored by the product of their marginals —
the action-only view of SPEC §6.3's E1, with no task knowledge. Candidate dicts::

    {"rank", "steps": [{"action", "object", "part", "target": None}, ...], "p"}
"""
from __future__ import annotations

import itertools
import math
import random

from intent.errors import SceneError

#: Above this many combined candidates the group is too large for the action-only view.
MAX_CANDIDATES = 100_000


def atoms_of(marginals, obj: str) -> list[tuple[str, str, float]]:
    """``[(action, part, p)]`` that OA affords on ``obj``'s detected parts."""
    return [(action, part, p) for (o, part, action), p in marginals.actions.items()
            if o == obj]


def rank(scene, marginals, rng: random.Random | None = None) -> list[dict]:
    """Atom tuples for the focus group, best first."""
    group = tuple(scene.group)
    per_object = [atoms_of(marginals, obj) for obj in group]
    count = math.prod(len(a) for a in per_object)
    if count > MAX_CANDIDATES:
        raise SceneError(f"--mode action: {count} atom combinations for "
                         f"{'+'.join(group)}; attend fewer objects")
    items = []
    for combo in itertools.product(*per_object):
        steps = [{"action": action, "object": obj, "part": part, "target": None}
                 for obj, (action, part, _) in zip(group, combo)]
        items.append((steps, math.prod(p for _, _, p in combo)))
    if rng is not None:
        rng.shuffle(items)
    items.sort(key=lambda item: -item[1])
    return [{"rank": i, "steps": steps, "p": p}
            for i, (steps, p) in enumerate(items, start=1)]


__all__ = ["rank", "atoms_of", "MAX_CANDIDATES"]
