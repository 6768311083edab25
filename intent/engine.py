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

import math
from dataclasses import dataclass
from typing import Mapping

from intent.errors import ProfileError, RuleBaseError, SceneError
from intent.scene import Scene

#: Names of the scene predicates the engine writes (the rule base reads them).
OBJECT_FACT = "object"
PART_FACT = "has_part"


# ---- what the engine hands to the reasoning ------------------------------------------

@dataclass(frozen=True)
class Step:
    """One step of an action sequence: ``action part(object) [→ target]``.

    ``part`` is None when the step acts with the held object as a whole (``placeOn → …``);
    ``target`` is None, ``("default", None)`` (the robot's own free place) or
    ``(object, part)``.
    """

    action: str
    object: str
    part: str | None
    target: tuple | None


@dataclass(frozen=True)
class FusionInstance:
    """One fusion rule applied to the focus group (SPEC §4)."""

    rule: str
    task: str
    objects: tuple
    parts: tuple            # ((object, part), ...)
    actions: tuple          # ((object, part, action), ...)
    steps: tuple            # (Step, ...)
    interval: tuple         # (Bel, Pl) of the rule
    e1_target: tuple        # ((action, object, part), ...): one per object


@dataclass
class Marginals:
    """Task and action marginals of one evaluation.

    ``tasks``: ``{(group_tuple, task): p}`` for the focus group and every single object;
    ``actions``: ``{(object, part, action): p}`` for every detected part.
    """

    tasks: dict
    actions: dict

    def group_tasks(self, group) -> dict:
        """``{task: p}`` of one group."""
        group = tuple(group)
        return {t: p for (g, t), p in self.tasks.items() if g == group}


# ---- habits -----------------------------------------------------------------------------

def _habit_key(key) -> tuple:
    """``((o1, ...), task)`` from a habit key; a group may be a tuple, list or 'a+b'."""
    try:
        group, task = key
    except (TypeError, ValueError):
        raise ProfileError(f"habit key {key!r}: expected (group, task)") from None
    if isinstance(group, str):
        group = tuple(group.split("+"))
    return tuple(str(o) for o in group), str(task)


def _habit_value(key, p) -> float:
    if isinstance(p, bool) or not isinstance(p, (int, float)) or math.isnan(p) \
            or not 0.0 <= float(p) <= 1.0:
        raise ProfileError(f"habit {'+'.join(key[0])}/{key[1]}: probability {p!r} is "
                           "outside [0, 1]")
    return float(p)


def normalise_habits(habits) -> dict:
    """``{((objects), task): p}`` with keys normalised and values checked (ProfileError)."""
    out = {}
    for key, p in (habits or {}).items():
        k = _habit_key(key)
        out[k] = _habit_value(k, p)
    return out


# ---- a compiled scene --------------------------------------------------------------------

def _term_str(t) -> str:
    return str(t)


class CompiledScene:
    """A scene's ground program compiled to an SDD, with one WMC manager per query."""

    def __init__(self, scene: Scene, sdd, robot_queries):
        from problog.evaluator import SemiringProbability
        from pysdd.sdd import WmcManager

        self.scene = scene
        self.structure = scene.structure
        self._sdd = sdd
        self._semiring = SemiringProbability()
        manager = sdd.get_manager()
        constraint = sdd.get_constraint_inode()
        self._constraint_trivial = manager.is_true(constraint)
        # Base weights by SDD variable: (positive, negative) in problog's internal form.
        weights = sdd.extract_weights(self._semiring)
        self._base = {}
        for atom, w in weights.items():
            var = sdd.atom2var.get(atom)
            if var is not None:
                self._base[var] = (float(w[0]), float(w[1]))
        # Atoms that belong to a non-trivial annotated disjunction: re-weighting one of
        # them goes through problog's constraint update (keeps the AD normalised).
        self._ad_atoms = set()
        for c in sdd.constraints():
            if c.is_nontrivial():
                self._ad_atoms.update(abs(n) for n in c.nodes)
        # One WmcManager per query on q ∧ C, and one on C for the normalisation.
        self.tasks_index = {}     # key -> query slot
        self.task_names = {}      # key -> the ground query term, task(jaco, use, knife)
        self.action_names = {}    # key -> action(jaco, cutWith, knife, cuttingPart)
        self.actions_index = {}
        self._managers = []
        self._constant = []       # p of a query that is ⊤ (no manager needed)
        habit_atoms: dict[tuple, list[int]] = {}
        for name, node in sdd.queries():
            if node is None:              # ⊥: not derivable for this scene
                continue
            key, kind = self._key(name)
            if key is None:
                continue
            slot = len(self._constant)
            if node == 0:                 # ⊤: deterministically true
                self._constant.append(1.0)
                self._managers.append(None)
            else:
                inode = manager.conjoin(sdd.get_inode(node), constraint)
                wmc = WmcManager(inode, log_mode=False)
                self._constant.append(None)
                self._managers.append(wmc)
            (self.tasks_index if kind == "task" else self.actions_index)[key] = slot
            (self.task_names if kind == "task" else self.action_names)[key] = name
            if kind == "task" and node != 0:
                habit_atoms[key] = self._choice_atoms(name, node)
        self._habit_atoms = habit_atoms
        self._z_manager = None if self._constraint_trivial else WmcManager(constraint,
                                                                           log_mode=False)
        self._current = dict(self._base)
        for wmc in self._all_managers():
            self._set(wmc, self._base)
        self.robot_queries = robot_queries

    # -- bookkeeping ----------------------------------------------------------------------

    @staticmethod
    def _key(name):
        """``((group), task)`` of a task query, ``(object, part, action)`` of an action."""
        args = [str(a) for a in name.args]
        if name.functor == "task" and len(args) >= 3:
            return (tuple(args[2:]), args[1]), "task"
        if name.functor == "action" and len(args) == 4:
            return (args[2], args[3], args[1]), "action"
        return None, None

    def _choice_atoms(self, name, node) -> list[int]:
        """The probabilistic ground nodes of the OT rules that derive query ``name``.

        Walks the ground formula below the query through and/or nodes and keeps the atoms
        that problog names after the query itself (``task(...)`` when the node *is* the
        query, ``choice(_, _, task(...), ...)`` otherwise).
        """
        sdd = self._sdd
        found, stack, seen = [], [abs(node)], set()
        while stack:
            i = stack.pop()
            if i in seen or i == 0:
                continue
            seen.add(i)
            n = sdd.get_node(i)
            kind = type(n).__name__
            if kind == "atom":
                aname = n.name
                head = aname.args[2] if aname is not None and aname.functor == "choice" \
                    and aname.arity >= 3 else aname
                if head == name and n.probability is not None:
                    found.append(i)
            else:
                stack.extend(abs(c) for c in n.children)
        return sorted(found)

    def _all_managers(self):
        out = [m for m in self._managers if m is not None]
        if self._z_manager is not None:
            out.append(self._z_manager)
        return out

    @staticmethod
    def _set(wmc, weights) -> None:
        for var, (pos, neg) in weights.items():
            wmc.set_literal_weight(var, pos)
            wmc.set_literal_weight(-var, neg)

    def habit_nodes(self, group, task) -> list[int]:
        """The ground node ids a habit for ``(group, task)`` re-weights ([] if none)."""
        return list(self._habit_atoms.get((tuple(group), task), ()))

    # -- evaluation -----------------------------------------------------------------------

    def _weights_for(self, habits) -> dict:
        """SDD-variable weights with the habits applied (only those that differ)."""
        overrides = {}          # atom -> probability
        for (group, task), p in habits.items():
            atoms = self._habit_atoms.get((group, task))
            if not atoms:
                continue        # not a derivable task of a group of this scene
            overrides[atoms[0]] = p
            for a in atoms[1:]:
                overrides[a] = 0.0
        if not overrides:
            return dict(self._base)
        if any(a in self._ad_atoms for a in overrides):
            # problog recomputes the annotated disjunctions' complements.
            overrides = self._normalised_ads(overrides)
            weights = self._sdd.extract_weights(self._semiring, weights=overrides)
            out = dict(self._base)
            for atom, w in weights.items():
                var = self._sdd.atom2var.get(atom)
                if var is not None:
                    out[var] = (float(w[0]), float(w[1]))
            return out
        out = dict(self._base)
        for atom, p in overrides.items():
            out[self._sdd.atom2var[atom]] = (p, 1.0 - p)
        return out

    def _normalised_ads(self, overrides: dict) -> dict:
        """Scale the other heads of an annotated disjunction whose member a habit raised.

        A habit p on one head h of ``p1::h1; ...; pk::hk`` keeps the others' ratios but
        shrinks them when needed so that p + Σ others <= 1 (the disjunction stays a
        distribution; its "none" weight is recomputed by problog).
        """
        out = dict(overrides)
        for c in self._sdd.constraints():
            if not c.is_nontrivial():
                continue
            members = [abs(n) for n in c.nodes]
            fixed = [a for a in members if a in overrides]
            if not fixed:
                continue
            others = [a for a in members if a not in overrides]
            given = sum(overrides[a] for a in fixed)
            rest = sum(float(self._sdd.get_node(a).probability) for a in others)
            if given + rest > 1.0 and rest > 0.0:
                scale = max(0.0, 1.0 - given) / rest
                for a in others:
                    out[a] = float(self._sdd.get_node(a).probability) * scale
        return out

    def evaluate(self, habits=None) -> Marginals:
        """Marginals with ``habits`` (``{(group, task): p}``) replacing the class priors.

        Only the literal weights that changed since the last evaluation are reset, then
        every query's WMC is propagated: microseconds per query, no re-grounding.
        """
        target = self._weights_for(normalise_habits(habits))
        changed = {v: w for v, w in target.items() if self._current.get(v) != w}
        if changed:
            for wmc in self._all_managers():
                self._set(wmc, changed)
            self._current.update(changed)
        z = 1.0 if self._z_manager is None else self._z_manager.propagate()
        if z <= 0.0:
            raise RuleBaseError("the rule base's annotated disjunctions leave no possible "
                                "world for this scene (normalisation 0)")
        values = []
        for const, wmc in zip(self._constant, self._managers):
            values.append(const if wmc is None else wmc.propagate() / z)
        tasks = {k: _clip(values[s]) for k, s in self.tasks_index.items()}
        actions = {k: _clip(values[s]) for k, s in self.actions_index.items()}
        return Marginals(tasks, actions)

    def __repr__(self) -> str:
        return (f"CompiledScene({'+'.join(self.scene.group)}: {len(self.tasks_index)} tasks, "
                f"{len(self.actions_index)} actions)")


def _clip(p: float) -> float:
    # WMC ratios may overshoot [0, 1] by rounding.
    return 0.0 if p < 0.0 else 1.0 if p > 1.0 else p


# ---- the engine --------------------------------------------------------------------------

class Engine:
    """The rule base prepared once; scenes compiled on demand and cached by structure."""

    def __init__(self, rulebase):
        from problog.engine import DefaultEngine

        self.rulebase = rulebase
        rulebase.check_loadable()
        self._engine = DefaultEngine()
        try:
            self._db = self._engine.prepare(rulebase.problog_program())
        except Exception as exc:   # problog raises its own error types
            raise RuleBaseError(f"{rulebase.directory}: problog cannot load the rule base: "
                                f"{exc}") from None
        self._compiled: dict[tuple, CompiledScene] = {}
        self._fusion: dict[tuple, list] = {}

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
        if compiled is None:
            compiled = self._compile(scene)
            self._compiled[scene.structure] = compiled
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
            inst = _fusion_instance(ans)
            if inst.task in derivable and (inst.rule, inst.objects) not in seen:
                seen.add((inst.rule, inst.objects))
                out.append(inst)
        self._fusion[key] = out
        return list(out)

    # -- export -----------------------------------------------------------------------------

    def export(self, scene, habits=None) -> str:
        """The complete program for stock ``problog``: rule files, scene, habits, queries.

        Without habits the rule files are printed verbatim. With habits, each OT clause
        (a probabilistic ``task/N`` clause) gets the guard ``\\+ intent_habit(Task,
        [Objects])`` and every habit that applies to the scene becomes
        ``intent_habit(task, [group]).`` plus ``p::task(robot, task, group...).`` — the
        program-text form of the engine's re-weighting, giving the same marginals.
        """
        scene = self.scene(scene)
        compiled = self.compile(scene)
        habits = {k: p for k, p in normalise_habits(habits).items()
                  if compiled.habit_nodes(*k)}
        out = [f"% Program exported by `intent export` for the scene {'+'.join(scene.group)}.",
               f"% Rule base: {self.rulebase.directory}",
               "% Stock problog on this file prints the marginals the engine uses."]
        for rf in self.rulebase.files:
            out.append(f"\n% ==== {rf.name} " + "=" * max(4, 70 - len(rf.name)))
            out.append(_guarded_file(rf) if habits else rf.text.rstrip("\n"))
        out.append("\n% ==== scene (attended objects and detected parts) " + "=" * 20)
        out.extend(f"{fact}." for fact in self.scene_facts(scene))
        if habits:
            out.append("\n% ==== learned habits: they replace the class prior " + "=" * 19)
            for (group, task), p in sorted(habits.items()):
                name = compiled.task_names[(group, task)]
                out.append(f"intent_habit({task}, [{', '.join(group)}]).")
                out.append(f"{p!r}::{name}.")
        out.append("\n% ==== queries " + "=" * 57)
        out.extend(f"query({q})." for q in self.queries(scene))
        return "\n".join(out) + "\n"


def _is_task_head(head) -> bool:
    return getattr(head, "functor", None) == "task" and getattr(head, "arity", 0) >= 3


def _guarded(rc) -> str | None:
    """The clause with the habit guard, or None if it is not a probabilistic OT clause."""
    from intent.rulebase import head_and_body
    head, body = head_and_body(rc.term)
    if isinstance(head, list):
        if any(_is_task_head(h) for h in head):
            raise RuleBaseError(f"{rc.file}:{rc.line}: export with habits cannot guard an "
                                "annotated disjunction of task heads; write one task per "
                                "rule")
        return None
    if not _is_task_head(head) or head.probability is None:
        return None
    objects = ", ".join(str(a) for a in head.args[2:])
    guard = f"\\+ intent_habit({head.args[1]}, [{objects}])"
    if body is None:
        return f"{head} :- {guard}."
    return f"{head} :- ({body}), {guard}."


def _guarded_file(rf) -> str:
    """A rule file's text with every OT clause replaced by its guarded form."""
    if any(rc.span is None for rc in rf.clauses):
        # The clauses could not be cut from the text: print them all as terms.
        lines = []
        for rc in rf.clauses:
            g = _guarded(rc)
            lines.append(g if g is not None else f"{rc.term}.")
        return "\n".join(lines)
    text, pieces, pos = rf.text, [], 0
    for rc in rf.clauses:
        g = _guarded(rc)
        if g is None:
            continue
        start, end = rc.span
        pieces.append(text[pos:start])
        pieces.append(g)
        pos = end
    pieces.append(text[pos:])
    return "".join(pieces).rstrip("\n")


def _python(term):
    """A problog constant/list term as Python: str, float, list."""
    from problog.logic import Constant, Term
    if isinstance(term, Constant):
        return float(term.value) if isinstance(term.value, (int, float)) else str(term)
    items = []
    t = term
    while isinstance(t, Term) and t.functor == "." and t.arity == 2:
        items.append(t.args[0])
        t = t.args[1]
    if isinstance(t, Term) and t.functor == "[]" and t.arity == 0 and (items or term is t):
        return [_python(i) for i in items]
    return str(term)


def _none(value):
    return None if value == "none" else value


def _fusion_instance(ans) -> FusionInstance:
    rid, task, objects, parts, actions, steps, interval, e1 = ans
    try:
        objects = tuple(str(o) for o in _python(objects))
        parts = tuple((str(p.args[0]), str(p.args[1])) for p in _items(parts))
        actions = tuple((str(a.args[0]), str(a.args[1]), str(a.args[2])) for a in _items(actions))
        out_steps = []
        for s in _items(steps):
            action, obj, part, target = s.args
            if str(target) == "none":
                tgt = None
            elif str(target) == "default":
                tgt = ("default", None)
            else:
                tgt = (str(target.args[0]), _none(str(target.args[1])))
            out_steps.append(Step(str(action), str(obj), _none(str(part)), tgt))
        bel, pl = (float(v) for v in _python(interval))
        e1_target = tuple((str(t.args[0]), str(t.args[1]), str(t.args[2])) for t in _items(e1))
    except (AttributeError, ValueError, TypeError, IndexError) as exc:
        raise RuleBaseError(f"fusion rule {rid}: malformed instance {ans}: {exc}") from None
    return FusionInstance(str(rid), str(task), objects, parts, actions, tuple(out_steps),
                          (bel, pl), e1_target)


def _items(term) -> list:
    from problog.logic import Term
    out = []
    while isinstance(term, Term) and term.functor == "." and term.arity == 2:
        out.append(term.args[0])
        term = term.args[1]
    return out


__all__ = ["Engine", "CompiledScene", "Marginals", "FusionInstance", "Step",
           "normalise_habits"]
