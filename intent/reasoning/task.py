"""Task candidates: the focus group's derivable tasks ranked by their OT marginal.

A candidate is ``{"rank", "task", "objects", "p"}`` (SPEC §8 ``--mode task``), where ``p`` is
the engine's marginal of ``task(X, task, objects...)`` — the class prior, or the user's
learned habit where there is one. Exact ties are put in random order by ``rng``
(``random.Random``) before the stable sort, so a tie is broken uniformly at random.
"""
from __future__ import annotations

import random


def rank(scene, marginals, rng: random.Random | None = None) -> list[dict]:
    """The focus group's tasks, best first."""
    group = tuple(scene.group)
    items = [(task, p) for (g, task), p in marginals.tasks.items() if g == group]
    if rng is not None:
        rng.shuffle(items)
    items.sort(key=lambda item: -item[1])
    return [{"rank": i, "task": task, "objects": list(group), "p": p}
            for i, (task, p) in enumerate(items, start=1)]


__all__ = ["rank"]
