"""An expression as a graph: each distinct node once, in an order where arguments come before
their users, with when each value is last needed.

Derivatives share sub-expressions (the product rule uses a factor and its derivative more
than once), so their trees are graphs whose fully expanded size can be exponential in the
formula's: every walk over them (evaluation, interval bounds, `uses`) goes through this
order, one visit per distinct node, and the evaluation frees each value after its last use,
so that memory follows the graph's `width`, not its size.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from eggscene.expression.tree import Node


@dataclass(frozen=True, eq=False)
class Program:
    """`roots`' distinct nodes in evaluation order.

    steps : the nodes, each after its arguments
    args : per step, the steps of its arguments
    roots : the step of each root, in the order given
    free : per step, the steps whose values are not needed after it (never a root's)
    width : the most values alive at once while running it (its memory, in values)
    """

    steps: tuple[Node, ...]
    args: tuple[tuple[int, ...], ...]
    roots: tuple[int, ...]
    free: tuple[tuple[int, ...], ...]
    width: int

    @property
    def size(self) -> int:
        """How many distinct nodes: the work of one evaluation, in operations per point."""
        return len(self.steps)


def program(roots: Sequence[Node]) -> Program:
    """The evaluation order of `roots` (iterative: a derivative's graph may be deep)."""
    index: dict[int, int] = {}
    steps: list[Node] = []
    args: list[tuple[int, ...]] = []
    for root in roots:
        if id(root) in index:
            continue
        stack: list[tuple[Node, bool]] = [(root, False)]
        while stack:
            node, ready = stack.pop()
            if id(node) in index:
                continue
            if ready or not node.args:
                index[id(node)] = len(steps)
                steps.append(node)
                args.append(tuple(index[id(a)] for a in node.args))
                continue
            stack.append((node, True))
            stack.extend((a, False) for a in reversed(node.args) if id(a) not in index)
    root_steps = tuple(index[id(r)] for r in roots)
    last = list(range(len(steps)))
    for k, step_args in enumerate(args):
        for a in step_args:
            last[a] = k
    kept = set(root_steps)
    free: list[list[int]] = [[] for _ in steps]
    for a, k in enumerate(last):
        if a not in kept and k > a:
            free[k].append(a)
        elif a not in kept:  # used by nothing (cannot happen for a reached node) or a leaf
            free[a].append(a)
    alive = width = 0
    for k in range(len(steps)):
        alive += 1
        width = max(width, alive)
        alive -= len(free[k])
    return Program(tuple(steps), tuple(args), root_steps, tuple(tuple(f) for f in free),
                   width)  # fmt: skip
