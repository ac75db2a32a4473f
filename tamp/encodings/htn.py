"""Instance -> Unified Planning HierarchicalProblem (total-order HTN).

The same types, fluents, objects and primitive actions as the classical encoding
(``build_domain``'s ``Vocabulary``), so every HTN plan's action sequence is a plan of
the classical problem and is validated there. The hierarchy fixes what has one sensible
order and leaves the real choices to the planner:

    insert_all      (handle the held blob, when a plan starts mid-episode,) park both
                    arms, look at the table j times, then insert_one_<colour> per blob,
                    colour block after colour block
    insert_one_c    which blob of colour c next: park, pick, handle
    handle(d)       insert directly, ask the user first, or insert an already known blob
    confident(d)    nothing (rotation already certain) or show the piece j more times
    put(r, o)       nothing (already there) or one assume_pose

The HTN is non-recursive: observation counts are one method per count, and the
number of insert_one subtasks is the number of blobs; it is written for one
instance (its start levels, blobs and colour blocks). Aries can prove optimality
only for non-recursive HTNs, and our own engine's bound is tighter without loops.
Each task's methods are added by a builder of their own, below.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from unified_planning.model import Parameter
from unified_planning.model.htn import HierarchicalProblem, Method, Task
from unified_planning.model.types import Type

from tamp.domain.instance import Instance
from tamp.encodings.classical import Vocabulary, build_domain
from tamp.encodings.contexts import BeliefGraph
from tamp.encodings.costs import CostMode
from tamp.encodings.split import split_costs, wrap_in_tasks


@dataclass(frozen=True)
class _Tasks:
    """The vocabulary, the compound tasks, and what stands for each primitive action (the
    action itself, or the task wrapping its constant-cost copies)."""

    problem: HierarchicalProblem
    v: Vocabulary
    primitive: Mapping[str, Any]
    put: Task
    look_table: Task
    confident: Task
    handle: Task
    insert_all: Task

    def act(self, name: str) -> Any:
        return self.primitive.get(name) or self.v.actions[name]


def encode_htn(
    inst: Instance,
    mode: CostMode = "real",
    graph: BeliefGraph | None = None,
    digits: int | None = None,
) -> HierarchicalProblem:
    """The HTN problem of ``inst``: the task insert_all over the classical primitives.

    ``digits``: round real costs to that many significant digits (for written files).
    """
    problem = HierarchicalProblem("shape_sorter_htn")
    v = build_domain(problem, inst, mode, graph, digits)
    # The task network decides what is inserted; the goal would only repeat it.
    problem.clear_goals()
    wrapped = wrap_in_tasks(problem, split_costs(problem)) if mode == "constant" else {}
    ty = v.types
    tasks = _Tasks(
        problem=problem,
        v=v,
        primitive=wrapped,
        put=Task("put", r=ty["robot"], o=ty["pose"]),
        look_table=Task("look_table"),
        confident=Task("confident", d=ty["blob"]),
        handle=Task("handle", d=ty["blob"]),
        insert_all=Task("insert_all"),
    )
    for t in (tasks.put, tasks.look_table, tasks.confident, tasks.handle, tasks.insert_all):
        problem.add_task(t)
    _put_methods(tasks)
    _look_table_methods(tasks)
    _confident_methods(tasks)
    _handle_methods(tasks)
    insert_one = _insert_one_methods(tasks, inst)
    _insert_all_method(tasks, inst, insert_one)
    problem.task_network.add_subtask(tasks.insert_all, ident="t1")
    return problem


def _put_methods(t: _Tasks) -> None:
    """put(r, o): already there, or one move."""
    f, ty = t.v.fluents, t.v.types
    m = Method("put_stay", r=ty["robot"], o=ty["pose"])
    m.set_task(t.put, m.parameter("r"), m.parameter("o"))
    m.add_precondition(f["robot_at"](m.parameter("r"), m.parameter("o")))
    _add_ordered(t.problem, m)
    m = Method("put_move", r=ty["robot"], o=ty["pose"], src=ty["pose"])
    r, o, src = m.parameter("r"), m.parameter("o"), m.parameter("src")
    m.set_task(t.put, r, o)
    m.add_precondition(f["robot_at"](r, src))
    m.add_precondition(f["move"](r, src, o))
    _sub(m, t.act("assume_pose"), r, src, o)
    _add_ordered(t.problem, m)


def _look_table_methods(t: _Tasks) -> None:
    """look_table: j observations, one method per j (no recursion). The start level is
    known, so the levels are constants: fewer variables for the planner to bind."""
    lv, o = t.v.levels, t.v.objects
    k_objs = [o[f"k{i}"] for i in range(lv.k_max + 1)]
    for j in range(lv.k_max - lv.k0 + 1):
        m = Method(f"look_table_{j}")
        m.set_task(t.look_table)
        m.add_precondition(t.v.fluents["k_at"](k_objs[lv.k0]))
        for i in range(lv.k0, lv.k0 + j):
            _sub(m, t.act("observe_table"), k_objs[i], k_objs[i + 1])
        _add_ordered(t.problem, m)


def _confident_methods(t: _Tasks) -> None:
    """confident(d): the rotation is already certain, or show the piece j more times,
    from level 0 (just picked) or from the level a mid-episode start holds."""
    f, ty, o, lv = t.v.fluents, t.v.types, t.v.objects, t.v.levels
    m = Method("confident_already", d=ty["blob"], m=ty["mlevel"])
    m.set_task(t.confident, m.parameter("d"))
    m.add_precondition(f["m_at"](m.parameter("m")))
    m.add_precondition(f["rot_ok"](m.parameter("m")))
    _add_ordered(t.problem, m)
    m_objs = [o[f"m{i}"] for i in range(lv.m_max + 1)]
    for start in sorted({0, lv.m0}):
        for j in range(1, lv.m_max - start + 1):
            m = Method(f"confident_from_m{start}_show_{j}", d=ty["blob"])
            d = m.parameter("d")
            m.set_task(t.confident, d)
            m.add_precondition(f["m_at"](m_objs[start]))
            _sub(m, t.put, o["catcher"], o["neutral"])
            _sub(m, t.put, o["picker"], o["show"])
            for i in range(start, start + j):
                _sub(m, t.act("show_blob"), d, m_objs[i], m_objs[i + 1])
            _add_ordered(t.problem, m)


def _handle_methods(t: _Tasks) -> None:
    """handle(d): the held blob d ends inserted: directly, after asking, or already known."""
    f, ty, o = t.v.fluents, t.v.types, t.v.objects
    picker, catcher, neutral = o["picker"], o["catcher"], o["neutral"]
    step_params = {
        "d": ty["blob"], "s": ty["shape"], "t": ty["step"], "c": ty["context"],
        "c2": ty["context"], "m": ty["mlevel"], "o": ty["pose"],
    }  # fmt: skip

    m, (d, s, st, c, c2, ml, pose) = _step_method(t, "handle_direct", step_params, "can_insert")
    _sub(m, t.put, picker, neutral)
    _sub(m, t.put, catcher, pose)
    _sub(m, t.act("insert"), d, s, st, c, c2, ml, pose)
    _add_ordered(t.problem, m)

    m, (d, s, st, c, c2, ml, pose) = _step_method(t, "handle_ask", step_params, "can_ask")
    _sub(m, t.put, picker, o["show"])
    _sub(m, t.act("receive_feedback"), d, s, st, c, c2)
    _sub(m, t.put, picker, neutral)
    _sub(m, t.put, catcher, pose)
    _sub(m, t.act("insert_committed"), d, s, ml, pose)
    _add_ordered(t.problem, m)

    m = Method("handle_known", d=ty["blob"], s=ty["shape"], m=ty["mlevel"], o=ty["pose"])
    d, s, ml, pose = (m.parameter(n) for n in ("d", "s", "m", "o"))
    m.set_task(t.handle, d)
    m.add_precondition(f["committed"](d, s))
    m.add_precondition(f["cavity_of"](pose, s))
    m.add_precondition(f["rot_ok"](ml))
    _sub(m, t.confident, d)
    _sub(m, t.put, picker, neutral)
    _sub(m, t.put, catcher, pose)
    _sub(m, t.act("insert_committed"), d, s, ml, pose)
    _add_ordered(t.problem, m)


def _step_method(
    t: _Tasks, name: str, params: dict[str, Type], can: str
) -> tuple[Method, tuple[Parameter, ...]]:
    """A handle(d) method over a step of the belief graph that ``can`` allows (can_insert,
    can_ask), its preconditions and its first subtask, confident(d); and its parameters."""
    f = t.v.fluents
    m = Method(name, **params)
    d, s, st, c, c2, ml, pose = (m.parameter(n) for n in params)
    m.set_task(t.handle, d)
    m.add_precondition(f["ctx"](c))
    m.add_precondition(f[can](st))
    _step_preconditions(m, f, d, s, st, c, c2, ml, pose)
    _sub(m, t.confident, d)
    return m, (d, s, st, c, c2, ml, pose)


def _insert_one_methods(t: _Tasks, inst: Instance) -> dict[str, Task]:
    """insert_one_<colour>: the planner chooses which blob of the colour is next.

    Colour blocks are independent (a piece's costs depend only on its own block's
    context, and every piece pays the same moves), so the blocks go in a fixed order
    and only the order within a block is left to the planner: the optimum is kept,
    and the search sees a sum of block sizes' subsets instead of all subsets.
    """
    f, o = t.v.fluents, t.v.objects
    insert_one: dict[str, Task] = {}
    for colour, rows, _ in inst.blocks():
        insert_one[colour] = Task(f"insert_one_{colour}")
        t.problem.add_task(insert_one[colour])
        for i in rows:
            d = o[inst.blobs[i].id]
            m = Method(f"insert_{inst.blobs[i].id}", k=t.v.types["klevel"])
            k = m.parameter("k")
            m.set_task(insert_one[colour])
            m.add_precondition(f["on_table"](d))
            m.add_precondition(f["pick_ok"](k))
            _sub(m, t.put, o["picker"], o["neutral"])
            _sub(m, t.put, o["catcher"], o["neutral"])
            _sub(m, t.act("pick"), d, k)
            _sub(m, t.handle, d)
            _add_ordered(t.problem, m)
    return insert_one


def _insert_all_method(t: _Tasks, inst: Instance, insert_one: Mapping[str, Task]) -> None:
    """insert_all: first the held blob (mid-episode), then park both arms and look at the
    table (observing needs both arms neutral), then one insert_one per blob on the table,
    block by block."""
    o = t.v.objects
    held = inst.init.holding
    m = Method("insert_all_blocks")
    m.set_task(t.insert_all)
    if held is not None:
        _sub(m, t.handle, o[held])
    _sub(m, t.put, o["picker"], o["neutral"])
    _sub(m, t.put, o["catcher"], o["neutral"])
    _sub(m, t.look_table)
    for colour, rows, _ in inst.blocks():
        for i in rows:
            if inst.blobs[i].id != held:
                _sub(m, insert_one[colour])
    _add_ordered(t.problem, m)


def _step_preconditions(m: Method, f: Mapping[str, Any], d: Any, s: Any, t: Any, c: Any,
                        c2: Any, ml: Any, o: Any) -> None:  # fmt: skip
    """Static facts that tie a step's parameters together (they prune grounding)."""
    m.add_precondition(f["step_from"](t, c))
    m.add_precondition(f["step_to"](t, c2))
    m.add_precondition(f["step_blob"](t, d))
    m.add_precondition(f["step_shape"](t, s))
    m.add_precondition(f["cavity_of"](o, s))
    m.add_precondition(f["rot_ok"](ml))


def _add_ordered(problem: HierarchicalProblem, m: Method) -> None:
    """Add a method whose subtasks run in the order they were added (total order).

    UP leaves subtasks unordered unless told; a partial-order HTN is a much harder
    problem (and outside our engine's kind).
    """
    if len(m.subtasks) > 1:
        m.set_ordered(*m.subtasks)
    problem.add_method(m)


def _sub(m: Method, task: Any, *args: Any) -> None:
    """Add a subtask with a name of its own (UP's default ids come from a process-wide
    counter, so the written HDDL would depend on what was built before)."""
    m.add_subtask(task, *args, ident=f"t{len(m.subtasks) + 1}")
