"""The paper's experiments on simulated users (SPEC §6): records, subjects, protocol,
methods, figures and report.

* :mod:`~intent.experiments.records` — the SPEC §6.1 CSV format, read with line numbers;
* :mod:`~intent.experiments.subjects` — three seeded simulated subjects;
* :mod:`~intent.experiments.knowledge` — a group's compiled rule base, re-weighted per state;
* :mod:`~intent.experiments.methods` — E1, E2, E3, the oracle, random and frequency rankers;
* :mod:`~intent.experiments.protocol` — the interaction count, training and test loop;
* :mod:`~intent.experiments.run` — the experiments (habits, timesteps, lr, ablation, all);
* :mod:`~intent.experiments.figures`, :mod:`~intent.experiments.report` — PNGs, Markdown.

Only :mod:`records` and :mod:`subjects` are imported eagerly by nothing heavy; the engine
(ProbLog) is loaded when a :class:`~intent.experiments.knowledge.KnowledgeBase` is built.
"""
