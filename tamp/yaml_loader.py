"""The YAML loader behind ``tamp.io.parse_yaml``: PyYAML's safe loader, refusing a key given
twice in one mapping, and the size of a composed document with its aliases expanded.

PyYAML composes aliases as references to one node, so composing is linear in the text;
what explodes is whatever walks the constructed data (a "billion laughs" document). The
expanded size is counted on the node graph, memoised per node, before construction.
"""

from __future__ import annotations

from typing import Any

import yaml


class StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)  # type: ignore[no-untyped-call]
            try:
                twice = key in seen
            except TypeError:  # an unhashable key; the base class says so
                break
            if twice:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r:.40} appears twice", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


def expanded_size(root: yaml.Node, limit: int) -> int:
    """The number of nodes under ``root`` with every alias expanded (stops past ``limit``;
    a recursive alias counts as more)."""
    sizes: dict[int, int] = {}
    visiting: set[int] = set()
    # Iterative post-order: a deep document must not exhaust Python's stack here.
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        if id(node) in sizes:
            continue
        children = _children(node)
        if not done and id(node) in visiting:
            return limit + 1  # a recursive alias (&a [*a]): infinite once expanded
        if done:
            visiting.discard(id(node))
            total = 1 + sum(sizes.get(id(c), 0) for c in children)
            sizes[id(node)] = total
            if total > limit:
                return total
            continue
        visiting.add(id(node))
        stack.append((node, True))
        stack.extend((c, False) for c in children if id(c) not in sizes)
    return sizes[id(root)]


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []
