"""The synchronous fast path ticks exactly as the awaited path does.

Leaves, and Sequences/Fallbacks of leaves, tick without a coroutine when they can
(``Node._fast``; see ``MemoryControl``).  These tests build random trees twice from one
description, force every node of the second copy onto the awaited path, tick both the
same way and compare everything observable: the statuses returned, every transition in
order, and every halt.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import anyio
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import aiobt
from aiobt import Status

Trace = list[tuple[str, ...]]

_OUTCOMES = {"S": Status.SUCCESS, "F": Status.FAILURE, "R": Status.RUNNING}


@dataclass(frozen=True)
class Leaf:
    kind: str  # "condition", "action" (StatefulAction), "success", "failure"
    script: str  # outcomes, used in turn: S, F (and R for actions)
    awaited: bool  # check()/on_running() is async def


@dataclass(frozen=True)
class Control:
    kind: str
    children: tuple[Leaf | Control, ...]


_CONTROLS: dict[str, Callable[..., aiobt.Node]] = {
    "Sequence": aiobt.Sequence,
    "Fallback": aiobt.Fallback,
    "SequenceWithMemory": aiobt.SequenceWithMemory,
    "ReactiveSequence": aiobt.ReactiveSequence,
    "ReactiveFallback": aiobt.ReactiveFallback,
}

leaves = st.builds(
    Leaf,
    kind=st.sampled_from(["condition", "action", "success", "failure"]),
    script=st.text("SFR", min_size=1, max_size=5),
    awaited=st.booleans(),
)
trees = st.recursive(
    leaves,
    lambda inner: st.builds(
        Control,
        kind=st.sampled_from(sorted(_CONTROLS)),
        children=st.lists(inner, min_size=1, max_size=5).map(tuple),
    ),
    max_leaves=12,
)


def _leaf(spec: Leaf, name: str, trace: Trace) -> aiobt.Node:
    outcomes = [_OUTCOMES[c] for c in spec.script]
    calls = [0]

    def next_outcome(allow_running: bool) -> Status:
        outcome = outcomes[calls[0] % len(outcomes)]
        calls[0] += 1
        if outcome is Status.RUNNING and not allow_running:
            return Status.FAILURE
        return outcome

    if spec.kind == "success":
        return aiobt.AlwaysSuccess(name=name)
    if spec.kind == "failure":
        return aiobt.AlwaysFailure(name=name)
    if spec.kind == "condition":
        if spec.awaited:

            class AsyncCheck(aiobt.Condition):
                async def check(self) -> Status:
                    await anyio.lowlevel.checkpoint()
                    return next_outcome(False)

            return AsyncCheck(name=name)

        class Check(aiobt.Condition):
            def check(self) -> Status:
                return next_outcome(False)

        return Check(name=name)

    class Scripted(aiobt.StatefulAction):
        def on_start(self) -> Any:
            return self._result()

        def on_running(self) -> Any:
            return self._result()

        def _result(self) -> Any:
            outcome = next_outcome(True)
            if not spec.awaited:
                return outcome

            async def later() -> Status:
                await anyio.lowlevel.checkpoint()
                return outcome

            return later()

        def on_halted(self) -> None:
            trace.append((self.path, "on_halted"))

    return Scripted(name=name)


def _build(spec: Leaf | Control, trace: Trace, counter: list[int]) -> aiobt.Node:
    counter[0] += 1
    name = f"n{counter[0]}"
    if isinstance(spec, Leaf):
        return _leaf(spec, name, trace)
    children = [_build(child, trace, counter) for child in spec.children]
    return _CONTROLS[spec.kind](*children, name=name)


async def _run(spec: Leaf | Control, ticks: int, fast: bool) -> tuple[Trace, bool]:
    trace: Trace = []
    root = _build(spec, trace, [0])
    tree = aiobt.Tree(root)
    any_fast = False
    for node in tree.nodes:
        any_fast = any_fast or node._fast
        if not fast:
            node._fast = False
    tree.add_observer(lambda node, old, new: trace.append((node.path, old.name, new.name)))
    async with tree:
        for _ in range(ticks):
            try:
                status = await tree.tick_exactly_once()
            except aiobt.AiobtError as exc:
                trace.append(("error", type(exc).__name__))
                break
            trace.append(("root", status.name))
        await tree.halt()
    return trace, any_fast


@pytest.mark.parametrize("backend", ["asyncio", "trio"])
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=trees, ticks=st.integers(1, 8))
def test_fast_and_awaited_paths_agree(backend: str, spec: Leaf | Control, ticks: int) -> None:
    async def both() -> None:
        fast, used_fast = await _run(spec, ticks, fast=True)
        slow, _ = await _run(spec, ticks, fast=False)
        assert fast == slow
        if isinstance(spec, Leaf) and spec.kind != "action":
            assert used_fast  # conditions and the built-in leaves are fast

    anyio.run(both, backend=backend)


async def _no_op(node: aiobt.Node) -> None:
    pass


def test_which_nodes_are_fast() -> None:
    class Plain(aiobt.Condition):
        def check(self) -> bool:
            return True

    class OwnTick(aiobt.Condition):
        async def tick(self) -> Status:
            return Status.SUCCESS

    class Slow(aiobt.Action):
        async def run(self) -> None:
            pass

    assert Plain()._fast
    assert aiobt.AlwaysSuccess()._fast
    assert not OwnTick()._fast  # an overridden tick is always awaited
    assert not Slow()._fast  # an Action starts a task
    assert aiobt.Sequence(Plain(), aiobt.AlwaysFailure())._fast
    assert not aiobt.Sequence(Plain(), Slow())._fast  # not every child is a fast leaf
    assert not aiobt.Sequence(aiobt.Sequence(Plain()))._fast  # controls of controls: awaited
    assert not aiobt.AsyncSequence(Plain())._fast  # it yields between children
    assert not aiobt.SequenceWithMemory(Plain())._fast
    conditioned = Plain().with_conditions(skip_if="false")
    assert not conditioned._fast  # conditions wrap the tick
    later = Plain()
    parent = aiobt.Fallback(aiobt.AlwaysFailure(), later)
    assert parent._fast
    later.set_tick_hooks(pre_tick=_no_op)  # Groot2 breakpoints do this
    assert not later._fast
    assert not parent._fast  # a fast control does not check its children one by one


@pytest.mark.anyio
async def test_hooks_installed_between_ticks_run() -> None:
    seen: list[str] = []
    later = aiobt.AlwaysSuccess(name="later")
    tree = aiobt.Tree(aiobt.Sequence(aiobt.AlwaysSuccess(name="first"), later, name="root"))
    async with tree:
        assert await tree.tick_exactly_once() is Status.SUCCESS

        async def pre_tick(node: aiobt.Node) -> None:
            seen.append(node.path)

        later.set_tick_hooks(pre_tick=pre_tick)
        assert await tree.tick_exactly_once() is Status.SUCCESS
    assert seen == ["root/later"]
