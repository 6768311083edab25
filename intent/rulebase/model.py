"""The loaded rule base: its files, its declarations, its problog program.

It answers "what is in it" (objects, classes, parts, tasks, actions, default parts, group
sizes) from the declaration facts. It knows the *vocabulary* the files use, never the
domain: every name comes from the files.
"""
from __future__ import annotations

from pathlib import Path

from intent.errors import RuleBaseError
from intent.rulebase.clauses import RuleFile, parse_file
from intent.rulebase.source import rule_file_paths, stock_directory
from intent.rulebase.terms import head_and_body, heads, name_of


class RuleBase:
    """A loaded rule base directory. Use :meth:`load`."""

    def __init__(self, directory: Path, files: list[RuleFile]):
        self.directory = Path(directory)
        self.files = files
        self._load_problems = None
        self._heads_at = None
        self._read_declarations()

    # -- loading --------------------------------------------------------------------------

    @classmethod
    def load(cls, logic_dir=None) -> "RuleBase":
        """Read every ``*.pl`` of ``logic_dir`` (None: the stock rule base), in name order.

        Raises :class:`RuleBaseError` when the directory is missing or holds no rule file.
        Nothing is executed: the files are parsed only. A file that cannot be read or
        parsed is kept (its clauses empty) so that :meth:`lint` can report it;
        :meth:`check_loadable` raises for it and for whatever :meth:`load_problems` finds.
        """
        directory = stock_directory() if logic_dir is None else Path(logic_dir)
        paths = rule_file_paths(directory)
        return cls(directory, [parse_file(p.name, p) for p in paths])

    def load_problems(self) -> list:
        """What keeps the rule base from being handed to problog, as file:line problems:
        files that cannot be read or parsed, constructs outside pure logic
        (:mod:`intent.rulebase.safety`) and probability labels problog would refuse
        (:mod:`intent.rulebase.probabilities`). Computed once."""
        if self._load_problems is None:
            from intent.rulebase.probabilities import probability_problems
            from intent.rulebase.safety import refusals
            problems = [rf.syntax_error for rf in self.files if rf.syntax_error is not None]
            if not problems:
                problems = refusals(self) + probability_problems(self)
            self._load_problems = problems
        return list(self._load_problems)

    def check_loadable(self) -> None:
        """Raise :class:`RuleBaseError` (file:line: reason) for the first of
        :meth:`load_problems`: nothing of such a rule base is ever run."""
        problems = self.load_problems()
        if problems:
            more = f" (and {len(problems) - 1} more: run intent lint)" \
                if len(problems) > 1 else ""
            raise RuleBaseError(f"{problems[0]}{more}")

    def clause_at(self, functor: str, arity: int, offset) -> tuple | None:
        """``(file, line)`` of the clause for ``functor/arity`` whose text holds character
        ``offset`` of its file (problog's node locations point into the clause), None if
        there is none."""
        self.locate(functor, arity, offset)       # builds the index
        if not isinstance(offset, int):
            return None
        for rc, h in self._heads_at.get((str(functor), int(arity)), ()):
            location = getattr(h, "location", None)
            if (isinstance(location, tuple) and location[1] == offset) or \
                    (rc.span is not None and rc.span[0] <= offset < rc.span[1]):
                return rc.file, rc.line
        return None

    def locate(self, functor: str, arity: int, offset=None) -> tuple | None:
        """``(file, line)`` of the rule base's clause for ``functor/arity``, for messages
        about a predicate problog was evaluating: the first of its clauses that calls
        the predicate itself (the recursive one), else the clause whose head starts at
        character ``offset`` (problog's node location), else its first clause; None when
        the rule base has no clause for it."""
        from intent.rulebase.terms import body_literals
        if self._heads_at is None:
            index: dict[tuple, list] = {}
            for rc in self.clauses():
                for h in heads(rc.term):
                    if hasattr(h, "functor"):
                        index.setdefault((str(h.functor), h.arity), []).append((rc, h))
            self._heads_at = index
        found = self._heads_at.get((str(functor), int(arity)))
        if not found:
            return None
        for rc, h in found:
            _, body = head_and_body(rc.term)
            if any(getattr(lit, "functor", None) == h.functor and lit.arity == h.arity
                   for lit in body_literals(body)):
                return rc.file, rc.line
        for rc, h in found:
            location = getattr(h, "location", None)
            if isinstance(location, tuple) and location[1] == offset:
                return rc.file, rc.line
        return found[0][0].file, found[0][0].line

    def clauses(self):
        """Every clause of every file, in file order."""
        for rf in self.files:
            yield from rf.clauses

    # -- declarations ---------------------------------------------------------------------

    def facts(self, functor: str, arity: int):
        """``(clause, args)`` of every plain fact ``functor(args...)`` (no probability)."""
        for rc in self.clauses():
            head, body = head_and_body(rc.term)
            if body is None and not isinstance(head, list) \
                    and getattr(head, "functor", None) == functor \
                    and head.arity == arity and head.probability is None:
                yield rc, head.args

    def _read_declarations(self) -> None:
        def names(functor, arity=1, index=0):
            out = []
            for _, args in self.facts(functor, arity):
                n = name_of(args[index])
                if n is not None and n not in out:
                    out.append(n)
            return tuple(out)

        self.classes = names("class")
        self.parts = names("part_name")
        self.tasks = names("task_name")
        self.actions = names("action_name")
        self.objects = names("object_class", 2, 0)
        self.subclasses = tuple((name_of(a[0]), name_of(a[1]))
                                for _, a in self.facts("subclass_of", 2))
        self.object_classes = tuple((name_of(a[0]), name_of(a[1]))
                                    for _, a in self.facts("object_class", 2))
        direct: dict[str, list[str]] = {}
        for o, c in self.object_classes:
            if c not in direct.setdefault(o, []):
                direct[o].append(c)
        self._direct_classes = direct
        defaults: dict[str, list[str]] = {}
        for _, args in self.facts("default_part", 2):
            obj, part = name_of(args[0]), name_of(args[1])
            if obj is not None and part is not None and part not in defaults.setdefault(obj, []):
                defaults[obj].append(part)
        self._defaults = {k: tuple(v) for k, v in defaults.items()}
        # The group sizes the OT rules cover: task(X, T, O1..On) has arity n + 2.
        sizes = set()
        for rc in self.clauses():
            for head in heads(rc.term):
                if head.functor == "task" and head.arity >= 3:
                    sizes.add(head.arity - 2)
        self.group_sizes = tuple(sorted(sizes))

    def default_parts(self, obj: str) -> tuple[str, ...]:
        """The parts ``obj`` has when a scene does not list them (rule file order)."""
        return self._defaults.get(obj, ())

    def classes_of(self, obj: str) -> tuple[str, ...]:
        """The classes ``obj`` belongs to, directly and through ``subclass_of``."""
        direct = list(self._direct_classes.get(obj, ()))
        out = list(direct)
        frontier = list(direct)
        while frontier:
            c = frontier.pop()
            for sub, sup in self.subclasses:
                if sub == c and sup not in out:
                    out.append(sup)
                    frontier.append(sup)
        return tuple(out)

    def problog_program(self):
        """All clauses as one problog ``SimpleProgram`` (raises if a file did not parse)."""
        from problog.program import SimpleProgram
        self.check_loadable()
        program = SimpleProgram()
        for rc in self.clauses():
            program.add_clause(rc.term)
        return program

    # -- lint -----------------------------------------------------------------------------

    def lint(self, alternatives: bool = False) -> list:
        """Every problem of the rule base, as ``file:line: message`` (empty: clean).

        ``alternatives``: accept more than one fusion rule for a task of the same objects
        (:class:`intent.rulebase.lint.Linter`).
        """
        from intent.rulebase.lint import Linter
        return Linter(self, alternatives=alternatives).run()

    def __repr__(self) -> str:
        return (f"RuleBase({str(self.directory)!r}: {len(self.objects)} objects, "
                f"{len(self.tasks)} tasks, {len(self.parts)} parts, {len(self.actions)} actions)")


__all__ = ["RuleBase"]
