"""Ground conditions of the HTN engine as formulas and their disjunctive normal forms.

A dynamic fact is one bit of a Python int; a precondition is a DNF of ``(pos_mask,
neg_mask)`` pairs, so disjunctions and quantifiers over finite types are exact.
"""

from __future__ import annotations

from typing import Any

from unified_planning.exceptions import UPUnsupportedProblemTypeError

# A ground condition before DNF conversion: True/False, a literal (2*fact for a positive
# literal, 2*fact + 1 for a negative one), or ("&" | "|", operands).
Formula = bool | int | tuple[str, tuple[Any, ...]]
# Disjunctive normal form: the condition holds iff some (pos, neg) pair has all pos bits set
# and no neg bit set.
Dnf = tuple[tuple[int, int], ...]

MAX_DISJUNCTS = 4096


def and_(items: list[Formula]) -> Formula:
    """The conjunction of ``items``, flattened: True operands drop out, a False one decides."""
    return _join("&", True, items)


def or_(items: list[Formula]) -> Formula:
    """The disjunction of ``items``, flattened: False operands drop out, a True one decides."""
    return _join("|", False, items)


def _join(op: str, unit: bool, items: list[Formula]) -> Formula:
    """``op`` ("&" or "|") over ``items``: ``unit`` (True for "&") drops out, its negation
    decides at once, and nested operands of ``op`` are spliced in."""
    out: list[Formula] = []
    for f in items:
        if f is unit:
            continue
        if f is (not unit):
            return not unit
        if isinstance(f, tuple) and f[0] == op:
            out.extend(f[1])
        else:
            out.append(f)
    if not out:
        return unit
    return out[0] if len(out) == 1 else (op, tuple(out))


def neg(f: Formula) -> Formula:
    if f is True:
        return False
    if f is False:
        return True
    if isinstance(f, int):
        return f ^ 1
    op, items = f
    negated = [neg(x) for x in items]
    return or_(negated) if op == "&" else and_(negated)


def to_dnf(f: Formula) -> Dnf:
    """Convert a ground formula to a DNF without contradictory or duplicate disjuncts."""
    if f is True:
        return ((0, 0),)
    if f is False:
        return ()
    if isinstance(f, int):
        bit = 1 << (f >> 1)
        return ((0, bit),) if f & 1 else ((bit, 0),)
    op, items = f
    if op == "|":
        seen: dict[tuple[int, int], None] = {}
        for item in items:
            for d in to_dnf(item):
                seen[d] = None
        return minimise(list(seen))
    pos = neg = 0
    rest: list[Formula] = []
    for item in items:  # merge plain literals first, so conjunctions stay cheap
        if isinstance(item, int) and not isinstance(item, bool):
            if item & 1:
                neg |= 1 << (item >> 1)
            else:
                pos |= 1 << (item >> 1)
        else:
            rest.append(item)
    if pos & neg:
        return ()
    acc = [(pos, neg)]
    for item in rest:
        acc = [(p | q, n | m) for p, n in acc for q, m in to_dnf(item) if not ((p | q) & (n | m))]
        if not acc:
            return ()
        if len(acc) > MAX_DISJUNCTS:
            raise UPUnsupportedProblemTypeError(
                f"a ground condition has more than {MAX_DISJUNCTS} disjuncts"
            )
    return minimise(list(dict.fromkeys(acc)))


def minimise(ds: list[tuple[int, int]]) -> Dnf:
    """Drop disjuncts subsumed by a weaker one (quadratic, but DNFs here are small)."""
    if len(ds) <= 1 or len(ds) > 256:
        return tuple(ds)
    ds.sort(key=lambda d: (d[0] | d[1]).bit_count())
    keep: list[tuple[int, int]] = []
    for p, n in ds:
        if not any(q & ~p == 0 and m & ~n == 0 for q, m in keep):
            keep.append((p, n))
    return tuple(keep)
