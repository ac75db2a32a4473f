"""Compile per-parameter action costs into constant ones, for engines that need that.

Aries accepts only constant action costs (``kind(cost) == Constant``), while our
encodings price observe_table, pick, show_blob, receive_feedback and insert by a
static function of one parameter. Each such action ``a(.., x, ..)`` becomes one copy
``a__o`` per object ``o`` of x's type that has a cost, with the extra precondition
``x == o`` and the constant cost f(o). The copies keep the original parameter list,
so mapping a plan back is only dropping the ``__o`` suffix (``original_name``).
In an HTN, each split action is wrapped in a task ``do_a`` with one method per copy,
and the methods that used ``a`` use ``do_a`` instead.

The cost functions themselves are then dropped: a static function that no action reads
is still a numeric fluent to a strict PDDL reader (it would need ``:numeric-fluents``,
which Fast Downward refuses), while ``(total-cost)`` with constant increases is plain
``:action-costs``, which both accept.
"""

from __future__ import annotations

from collections import OrderedDict

from unified_planning.model import Action, Fluent, InstantaneousAction, Problem
from unified_planning.model.htn import HierarchicalProblem, Method, Task
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.shortcuts import Equals

SEPARATOR = "__"


def original_name(action_name: str) -> str:
    return action_name.split(SEPARATOR, 1)[0]


def split_costs(problem: Problem) -> dict[str, list[InstantaneousAction]]:
    """Replace fluent-cost actions by constant-cost copies, in place.

    Returns the copies of each split action by original name.
    """
    (metric,) = problem.quality_metrics
    assert isinstance(metric, MinimizeActionCosts)
    old = list(problem.actions)
    costs = {a: metric.get_action_cost(a) for a in old}
    problem.clear_actions()
    problem.clear_quality_metrics()
    new_costs: dict[Action, object] = {}
    copies: dict[str, list[InstantaneousAction]] = {}
    for a in old:
        assert isinstance(a, InstantaneousAction)
        cost = costs[a]
        if cost is None or cost.is_constant():
            problem.add_action(a)
            new_costs[a] = cost
            continue
        (arg,) = cost.args
        param = arg.parameter()
        fluent = cost.fluent()
        for obj in problem.objects(param.type):
            value = problem.initial_value(fluent(obj))
            if value.constant_value() == 0:  # no cost defined: the action never applies
                continue
            b = InstantaneousAction(
                f"{a.name}{SEPARATOR}{obj.name}",
                OrderedDict((p.name, p.type) for p in a.parameters),
            )
            for pre in a.preconditions:
                b.add_precondition(pre)
            b.add_precondition(Equals(b.parameter(param.name), obj))
            for e in a.effects:
                b.add_effect(e.fluent, e.value, e.condition)
            problem.add_action(b)
            new_costs[b] = value
            copies.setdefault(a.name, []).append(b)
    problem.add_quality_metric(MinimizeActionCosts(new_costs))  # type: ignore[arg-type]
    _drop_fluents(
        problem, {c.fluent() for c in costs.values() if c is not None and c.is_fluent_exp()}
    )
    return copies


def _drop_fluents(problem: Problem, gone: set[Fluent]) -> None:
    """Remove fluents that nothing reads any more, with their initial values."""
    keep = [(f, problem.fluents_defaults.get(f)) for f in problem.fluents if f not in gone]
    problem.clear_fluents()
    for f, default in keep:
        problem.add_fluent(f, default_initial_value=default)
    # UP has no call to forget initial values; explicit_initial_values is its own table.
    values = problem.explicit_initial_values
    for key in [k for k in values if k.fluent() in gone]:
        del values[key]


def wrap_in_tasks(
    problem: HierarchicalProblem, copies: dict[str, list[InstantaneousAction]]
) -> dict[str, Task]:
    """For an HTN: one task per split action, with one method per constant-cost copy."""
    tasks: dict[str, Task] = {}
    for name, actions in copies.items():
        params = OrderedDict((p.name, p.type) for p in actions[0].parameters)
        task = Task(f"do_{name}", params)
        problem.add_task(task)
        for b in actions:
            m = Method(f"do_{b.name}", params)
            m.set_task(task, *m.parameters)
            m.add_subtask(b, *m.parameters, ident="t1")
            problem.add_method(m)
        tasks[name] = task
    return tasks
