"""The ProbLog engine: one scene's program, grounded and compiled once, re-weighted fast.

SPEC §11's method, in four costs:

1. ``Engine(rulebase)`` parses the rule files and prepares problog's ``ClauseDB`` once per
   process (``DefaultEngine.prepare``).
2. ``engine.compile(scene)`` extends that database with the scene's facts
   (``object(O).``, ``has_part(O, P).``) and grounds only the scene's queries
   (query-driven: the cost does not grow with the number of objects the rule base
   knows), then compiles the ground program into an SDD (problog's ``SDD``, PySDD).
   Cached per scene *structure* (objects in order, detected part names).
3. ``compiled.evaluate(habits)`` re-weights and re-counts: each query keeps its own
   ``pysdd.sdd.WmcManager`` on ``query ∧ constraints``; new weights are set on the
   literals of the ground nodes they belong to, and

       P(q) = WMC(q ∧ C) / WMC(C)

   where C is the conjunction of the annotated-disjunction constraints (C = ⊤ when the
   rule base has none). No re-grounding, no recompilation.
4. Weights are keyed by ground node, not by name: a habit ``((group), task) -> p``
   (architecture decision 3) finds the ground choice node(s) of the OT rule(s) that
   derive ``task(X, task, group...)`` and gives the first weight ``p`` and any other 0,
   so the marginal is exactly ``p`` (the OT bodies are deterministic given the scene). A
   choice node that belongs to a non-trivial annotated disjunction is re-weighted through
   problog's own constraint update, which recomputes the disjunction's "none of them"
   weight, so it stays normalised.

Queries per scene (decision 1): ``task(X, T, O)`` for every object, ``task(X, T, O1..On)``
for the focus group when the rule base has task rules of that arity, and
``action(X, A, O, P)`` for every detected part. Only derivable answers appear in the
marginals.

Detection confidences are not ProbLog weights (decision 2); they are the D-S layer's.
"""
from __future__ import annotations

from collections import OrderedDict

from intent.engine.compiled import CompiledScene, Marginals, normalise_habits
from intent.engine.fusion import FusionInstance, Step, from_answer
from intent.errors import RuleBaseError
from intent.scene import Scene

#: Names of the scene predicates the engine writes (the rule base reads them).
OBJECT_FACT = "object"
PART_FACT = "has_part"


class Engine:
    """The rule base prepared once; scenes compiled on demand and cached by structure."""

    #: Scene structures kept compiled (least recently used dropped first): a long session
    #: with noisy part detections must not grow without bound.
    MAX_CACHED = 256

    def __init__(self, rulebase, max_cached: int | None = None):
        from problog.engine import DefaultEngine

        self.rulebase = rulebase
        rulebase.check_loadable()
        self._engine = DefaultEngine()
        try:
            self._db = self._engine.prepare(rulebase.problog_program())
        except Exception as exc:   # problog raises its own error types
            raise RuleBaseError(f"{rulebase.directory}: problog cannot load the rule base: "
                                f"{exc}") from None
        self.max_cached = self.MAX_CACHED if max_cached is None else int(max_cached)
        self._compiled: OrderedDict[tuple, CompiledScene] = OrderedDict()
        self._fusion: OrderedDict[tuple, list] = OrderedDict()

    # -- the scene's program ----------------------------------------------------------------

    def scene(self, scene) -> Scene:
        return Scene.of(scene, self.rulebase)

    def scene_facts(self, scene: Scene) -> list:
        """The problog facts a scene adds: ``object(O).`` and ``has_part(O, P).``"""
        from problog.logic import Term
        facts = []
        for o in scene.objects:
            facts.append(Term(OBJECT_FACT, Term(o.name)))
            for p in o.parts:
                facts.append(Term(PART_FACT, Term(o.name), Term(p)))
        return facts

    def queries(self, scene: Scene) -> list:
        """The scene's queries (decision 1), with variables for the robot, task, action."""
        from problog.logic import Term, Var
        out = []
        for o in scene.objects:
            out.append(Term("task", Var("X"), Var("T"), Term(o.name)))
        group = scene.group
        if len(group) > 1 and len(group) in self.rulebase.group_sizes:
            out.append(Term("task", Var("X"), Var("T"), *[Term(n) for n in group]))
        for o in scene.objects:
            for p in o.parts:
                out.append(Term("action", Var("X"), Var("A"), Term(o.name), Term(p)))
        return out

    def _scene_db(self, scene: Scene):
        db = self._db.extend()
        for fact in self.scene_facts(scene):
            db.add_fact(fact)
        return db

    # -- compile / evaluate -----------------------------------------------------------------

    def compile(self, scene) -> CompiledScene:
        """The scene's compiled program, cached by structure (names and part names)."""
        scene = self.scene(scene)
        compiled = self._compiled.get(scene.structure)
        if compiled is not None:
            self._compiled.move_to_end(scene.structure)
        if compiled is None:
            compiled = self._compile(scene)
            self._compiled[scene.structure] = compiled
            _trim(self._compiled, self.max_cached)
        return compiled

    def _compile(self, scene: Scene) -> CompiledScene:
        from problog.formula import LogicFormula
        from problog.sdd_formula import SDD

        db = self._scene_db(scene)
        queries = self.queries(scene)
        try:
            ground = self._engine.ground_all(db, queries=queries, target=LogicFormula())
            sdd = SDD.create_from(ground)
        except Exception as exc:
            raise RuleBaseError(f"{self.rulebase.directory}: grounding the scene "
                                f"{'+'.join(scene.group)} failed: {exc}") from None
        return CompiledScene(scene, sdd, queries)

    def evaluate(self, scene, habits=None) -> Marginals:
        """``compile(scene).evaluate(habits)``."""
        return self.compile(scene).evaluate(habits)

    # -- fusion rules -----------------------------------------------------------------------

    def fusion_instances(self, scene) -> list[FusionInstance]:
        """The fusion-rule instances of the focus group whose task is derivable for it."""
        scene = self.scene(scene)
        key = scene.structure
        cached = self._fusion.get(key)
        if cached is not None:
            self._fusion.move_to_end(key)
        if cached is not None:
            return list(cached)
        from problog.logic import Term, list2term
        compiled = self.compile(scene)
        group = scene.group
        derivable = {t for (g, t) in compiled.tasks_index if g == group}
        goal = Term("fusion", None, None, list2term([Term(n) for n in group]),
                    None, None, None, None, None)
        try:
            answers = self._engine.query(self._scene_db(scene), goal)
        except Exception as exc:
            raise RuleBaseError(f"{self.rulebase.directory}: fusion rules for "
                                f"{'+'.join(group)} failed: {exc}") from None
        out, seen = [], set()
        for ans in answers:
            inst = from_answer(ans)
            if inst.task in derivable and inst not in seen:   # problog may repeat answers
                seen.add(inst)
                out.append(inst)
        self._fusion[key] = out
        _trim(self._fusion, self.max_cached)
        return list(out)

    # -- export -----------------------------------------------------------------------------

    def export(self, scene, habits=None) -> str:
        """The complete program for stock ``problog``: rule files, scene, habits, queries
        (see :mod:`intent.engine.export`); problog prints the marginals ``evaluate`` gives."""
        from intent.engine.export import program_text
        scene = self.scene(scene)
        compiled = self.compile(scene)
        habits = {k: p for k, p in normalise_habits(habits).items()
                  if compiled.habit_nodes(*k)}
        return program_text(self, scene, habits)


def _trim(cache: OrderedDict, size: int) -> None:
    while len(cache) > max(1, size):
        cache.popitem(last=False)


__all__ = ["Engine", "CompiledScene", "Marginals", "FusionInstance", "Step",
           "normalise_habits"]
