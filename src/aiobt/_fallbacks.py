"""The Fallback family: Fallback, AsyncFallback, ReactiveFallback.

Each follows BT.CPP v4 exactly (``src/controls/fallback_node.cpp``,
``reactive_fallback.cpp``).  A fallback tries its children in order until one
succeeds ("Selector" or "Priority" in other frameworks):

================ ===================== ========================= ===================
control          child returns RUNNING  a child failed             failed children
                                        synchronously              before a RUNNING one
================ ===================== ========================= ===================
Fallback         tick it again          next child, same tick      not re-ticked
AsyncFallback    tick it again          **yield**, then next child not re-ticked
ReactiveFallback restart from child 0   next child, same tick      re-ticked every tick
================ ===================== ========================= ===================

*Yield*: when a child that was IDLE before this tick fails and it is not the last
child, return RUNNING and emit the wake-up signal.  The tree passes through the event
loop and ticks again at once, so a reactive parent can interrupt the fallback before
the next child starts.
"""

from __future__ import annotations

from ._node import ControlNode, Node, _halt_and_reset
from ._status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status

__all__ = ["AsyncFallback", "Fallback", "ReactiveFallback"]


class Fallback(ControlNode):
    """Tick the children in order until one succeeds or runs.

    * RUNNING child: return RUNNING; the next tick resumes at that child.
    * SUCCESS: halt/reset every child, return SUCCESS.
    * FAILURE or SKIPPED: go on to the next child.

    Returns FAILURE when every child failed, SKIPPED when every child was skipped (also
    with no children at all).
    """

    __slots__ = ("_index", "_skipped")
    _tick_stores_status = True
    _asynchronous = False

    def __init__(self, *children: Node, name: str | None = None) -> None:
        super().__init__(*children, name=name)
        self._index = 0
        self._skipped = 0

    async def tick(self) -> Status:
        """Tick from the remembered child on (see the class docstring)."""
        children = self._children
        count = len(children)
        if self._status is not RUNNING:
            if self._status is IDLE:
                self._skipped = 0
            self._set_status(RUNNING)
        index = self._index
        while index < count:
            child = children[index]
            previous = child._status
            try:
                status = await child.execute_tick()
            except BaseException:
                self._index = index  # keep the place, as BT.CPP does when a child throws
                raise
            if status is FAILURE:
                index += 1
                tree = self._tree  # BT.CPP: no yield for a node outside a tree
                if self._asynchronous and previous is IDLE and index < count and tree is not None:
                    self._index = index
                    tree.wake()
                    return RUNNING
            elif status is RUNNING:
                self._index = index
                return RUNNING
            elif status is SUCCESS:
                self._index = 0
                if not self._reset_completed_children():
                    await self.reset_children()
                self._set_status(SUCCESS)
                return SUCCESS
            elif status is SKIPPED:
                index += 1
                self._skipped += 1
            else:
                raise self._idle_child(child)
        all_skipped = self._skipped == count
        if not self._reset_completed_children():
            await self.reset_children()
        self._index = 0
        self._skipped = 0
        if all_skipped:
            return SKIPPED
        self._set_status(FAILURE)
        return FAILURE

    async def halt(self) -> None:
        """Halt as every control does, then forget the current child."""
        # BT.CPP clears the counters first; clearing them last is the same unless the
        # halt is cancelled half-way, and then the index still points at a RUNNING child.
        await super().halt()
        self._index = 0
        self._skipped = 0


class AsyncFallback(Fallback):
    """A :class:`Fallback` that yields after each child that failed within one tick.

    Yielding (RUNNING plus the wake-up signal) makes the fallback interruptible between
    children: a reactive parent re-checks its conditions before the next child starts.
    """

    __slots__ = ()
    _asynchronous = True


class ReactiveFallback(ControlNode):
    """A fallback that re-ticks every child from the first on each tick.

    Use it to interrupt a running child as soon as an earlier condition succeeds.

    * RUNNING child: halt every other child, return RUNNING.
    * SUCCESS: halt/reset every child, return SUCCESS.
    * FAILURE: next child.  SKIPPED: reset that child (so it can be skipped again), next.

    Returns FAILURE when every child failed, SKIPPED when every child was skipped.
    """

    __slots__ = ()
    _tick_stores_status = True

    async def tick(self) -> Status:
        """Tick every child from the first (see the class docstring)."""
        self._set_status(RUNNING)
        children = self._children
        all_skipped = True
        for child in children:
            status = await child.execute_tick()
            if status is FAILURE:
                all_skipped = False
            elif status is RUNNING:
                # Halt a RUNNING sibling, reset the completed ones (BT.CPP: haltChild(i)
                # for every i != index).
                if not self._reset_completed_children(child):
                    await self._reset_children(child)
                return RUNNING
            elif status is SUCCESS:
                if not self._reset_completed_children():
                    await self.reset_children()
                self._set_status(SUCCESS)
                return SUCCESS
            elif status is SKIPPED:
                await _halt_and_reset(child)
            else:
                raise self._idle_child(child)
        if not self._reset_completed_children():
            await self.reset_children()
        if all_skipped:
            return SKIPPED
        self._set_status(FAILURE)
        return FAILURE
