"""Instance -> Unified Planning HierarchicalProblem (total-order HTN).

The same types, fluents, objects and primitive actions as the classical encoding
(``build_domain``), so every HTN plan's action sequence is a plan of the classical
problem and is validated there. The hierarchy fixes what has one sensible order and
leaves the real choices to the planner:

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
"""

from __future__ import annotations

from typing import Any

from unified_planning.model.htn import HierarchicalProblem, Method, Task

from tamp.domain.instance import Instance
from tamp.encodings.classical import build_domain, level_bounds
from tamp.encodings.costs import CostMode
from tamp.encodings.split import split_costs, wrap_in_tasks


def encode_htn(
    inst: Instance, mode: CostMode = "real", digits: int | None = None
) -> HierarchicalProblem:
    """The HTN problem of ``inst``: the task insert_all over the classical primitives.

    ``digits``: round real costs to that many significant digits (for written files).
    """
    problem = HierarchicalProblem("shape_sorter_htn")
    build_domain(problem, inst, mode, digits)
    # The task network decides what is inserted; the goal would only repeat it.
    problem.clear_goals()
    wrapped = wrap_in_tasks(problem, split_costs(problem)) if mode == "constant" else {}

    def act(name: str) -> Any:
        return wrapped.get(name) or problem.action(name)

    lv = level_bounds(inst)
    ty = problem.user_type
    robot, pose, blob, shape = ty("robot"), ty("pose"), ty("blob"), ty("shape")
    klevel, mlevel, context, step = ty("klevel"), ty("mlevel"), ty("context"), ty("step")
    f = {fl.name: fl for fl in problem.fluents}
    picker, catcher = problem.object("picker"), problem.object("catcher")
    neutral, show = problem.object("neutral"), problem.object("show")

    put = Task("put", r=robot, o=pose)
    look_table = Task("look_table")
    confident = Task("confident", d=blob)
    handle = Task("handle", d=blob)
    insert_all = Task("insert_all")
    for t in (put, look_table, confident, handle, insert_all):
        problem.add_task(t)

    # put(r, o): already there, or one move.
    m = Method("put_stay", r=robot, o=pose)
    m.set_task(put, m.parameter("r"), m.parameter("o"))
    m.add_precondition(f["robot_at"](m.parameter("r"), m.parameter("o")))
    _add_ordered(problem, m)
    m = Method("put_move", r=robot, o=pose, src=pose)
    r, o, src = m.parameter("r"), m.parameter("o"), m.parameter("src")
    m.set_task(put, r, o)
    m.add_precondition(f["robot_at"](r, src))
    m.add_precondition(f["move"](r, src, o))
    _sub(m, act("assume_pose"), r, src, o)
    _add_ordered(problem, m)

    # look_table: j observations, one method per j (no recursion). The start level is
    # known, so the levels are constants: fewer variables for the planner to bind.
    k_objs = [problem.object(f"k{i}") for i in range(lv.k_max + 1)]
    for j in range(lv.k_max - lv.k0 + 1):
        m = Method(f"look_table_{j}")
        m.set_task(look_table)
        m.add_precondition(f["k_at"](k_objs[lv.k0]))
        for i in range(lv.k0, lv.k0 + j):
            _sub(m, act("observe_table"), k_objs[i], k_objs[i + 1])
        _add_ordered(problem, m)

    # confident(d): the rotation is already certain, or show the piece j more times,
    # from level 0 (just picked) or from the level a mid-episode start holds.
    m = Method("confident_already", d=blob, m=mlevel)
    m.set_task(confident, m.parameter("d"))
    m.add_precondition(f["m_at"](m.parameter("m")))
    m.add_precondition(f["rot_ok"](m.parameter("m")))
    _add_ordered(problem, m)
    m_objs = [problem.object(f"m{i}") for i in range(lv.m_max + 1)]
    for start in sorted({0, lv.m0}):
        for j in range(1, lv.m_max - start + 1):
            m = Method(f"confident_from_m{start}_show_{j}", d=blob)
            d = m.parameter("d")
            m.set_task(confident, d)
            m.add_precondition(f["m_at"](m_objs[start]))
            _sub(m, put, catcher, neutral)
            _sub(m, put, picker, show)
            for i in range(start, start + j):
                _sub(m, act("show_blob"), d, m_objs[i], m_objs[i + 1])
            _add_ordered(problem, m)

    # handle(d): the held blob d ends inserted.
    m = Method("handle_direct", d=blob, s=shape, t=step, c=context, c2=context, m=mlevel, o=pose)
    d, s, t, c, c2, ml, o = (m.parameter(n) for n in ("d", "s", "t", "c", "c2", "m", "o"))
    m.set_task(handle, d)
    m.add_precondition(f["ctx"](c))
    m.add_precondition(f["can_insert"](t))
    _step_preconditions(m, f, d, s, t, c, c2, ml, o)
    _sub(m, confident, d)
    _sub(m, put, picker, neutral)
    _sub(m, put, catcher, o)
    _sub(m, act("insert"), d, s, t, c, c2, ml, o)
    _add_ordered(problem, m)

    m = Method("handle_ask", d=blob, s=shape, t=step, c=context, c2=context, m=mlevel, o=pose)
    d, s, t, c, c2, ml, o = (m.parameter(n) for n in ("d", "s", "t", "c", "c2", "m", "o"))
    m.set_task(handle, d)
    m.add_precondition(f["ctx"](c))
    m.add_precondition(f["can_ask"](t))
    _step_preconditions(m, f, d, s, t, c, c2, ml, o)
    _sub(m, confident, d)
    _sub(m, put, picker, show)
    _sub(m, act("receive_feedback"), d, s, t, c, c2)
    _sub(m, put, picker, neutral)
    _sub(m, put, catcher, o)
    _sub(m, act("insert_committed"), d, s, ml, o)
    _add_ordered(problem, m)

    m = Method("handle_known", d=blob, s=shape, m=mlevel, o=pose)
    d, s, ml, o = (m.parameter(n) for n in ("d", "s", "m", "o"))
    m.set_task(handle, d)
    m.add_precondition(f["committed"](d, s))
    m.add_precondition(f["cavity_of"](o, s))
    m.add_precondition(f["rot_ok"](ml))
    _sub(m, confident, d)
    _sub(m, put, picker, neutral)
    _sub(m, put, catcher, o)
    _sub(m, act("insert_committed"), d, s, ml, o)
    _add_ordered(problem, m)

    # insert_one_<colour>: the planner chooses which blob of the colour is next.
    # Colour blocks are independent (a piece's costs depend only on its own block's
    # context, and every piece pays the same moves), so the blocks go in a fixed order
    # and only the order within a block is left to the planner: the optimum is kept,
    # and the search sees a sum of block sizes' subsets instead of all subsets.
    blocks = inst.blocks()
    insert_one = {}
    for colour, rows, _ in blocks:
        insert_one[colour] = Task(f"insert_one_{colour}")
        problem.add_task(insert_one[colour])
        for i in rows:
            d = problem.object(inst.blobs[i].id)
            m = Method(f"insert_{inst.blobs[i].id}", k=klevel)
            k = m.parameter("k")
            m.set_task(insert_one[colour])
            m.add_precondition(f["on_table"](d))
            m.add_precondition(f["pick_ok"](k))
            _sub(m, put, picker, neutral)
            _sub(m, put, catcher, neutral)
            _sub(m, act("pick"), d, k)
            _sub(m, handle, d)
            _add_ordered(problem, m)

    # insert_all: first the held blob (mid-episode), then one insert_one per blob on
    # the table, block by block.
    held = inst.init.holding
    m = Method("insert_all_blocks")
    m.set_task(insert_all)
    if held is not None:
        _sub(m, handle, problem.object(held))
    for sub in _start(put, look_table, picker, catcher, neutral):
        _sub(m, *sub)
    for colour, rows, _ in blocks:
        for i in rows:
            if inst.blobs[i].id != held:
                _sub(m, insert_one[colour])
    _add_ordered(problem, m)

    problem.task_network.add_subtask(insert_all, ident="t1")
    return problem


def _start(put: Task, look_table: Task, picker: object, catcher: object,
           neutral: object) -> list[tuple[object, ...]]:  # fmt: skip
    """Park both arms and look at the table (observing needs both arms neutral)."""
    return [(put, picker, neutral), (put, catcher, neutral), (look_table,)]


def _step_preconditions(m: Method, f: dict[str, Any], d: Any, s: Any, t: Any, c: Any, c2: Any,
                        ml: Any, o: Any) -> None:  # fmt: skip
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
