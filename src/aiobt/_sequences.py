"""The Sequence family: Sequence, AsyncSequence, SequenceWithMemory, ReactiveSequence.

Each follows BT.CPP v4 exactly (``src/controls/sequence_node.cpp``,
``sequence_with_memory_node.cpp``, ``reactive_sequence.cpp``):

================== ===================== ====================== ===================
control            a tick starts at      a child succeeded       halt() resets index
                                         synchronously
================== ===================== ====================== ===================
Sequence           the remembered child  next child, same tick   yes
AsyncSequence      the remembered child  yield (see below)       yes
SequenceWithMemory the remembered child  yield (always)          **no**
ReactiveSequence   child 0, every tick   next child, same tick   n/a
================== ===================== ====================== ===================

*Yield*: when a child that was IDLE before this tick succeeds and it is not the last
child, return RUNNING and emit the wake-up signal instead of ticking the next child.
The tree then passes through the event loop and ticks the root again at once, so
reactive ancestors re-check their conditions between children.
"""

from __future__ import annotations

from ._node import ControlNode
from ._ordered import MemoryControl, ReactiveControl
from ._status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status

__all__ = ["AsyncSequence", "ReactiveSequence", "Sequence", "SequenceWithMemory"]


class Sequence(MemoryControl):
    """Tick the children in order until one fails or runs.

    * RUNNING child: return RUNNING; the next tick resumes at that child.
    * FAILURE: halt/reset every child, return FAILURE; the next run starts over.
    * SUCCESS or SKIPPED: go on to the next child.

    Returns SUCCESS when every child succeeded, SKIPPED when every child was skipped
    (also with no children at all).
    """

    __slots__ = ()
    _next_on = SUCCESS
    _stop_on = FAILURE


class AsyncSequence(Sequence):
    """A :class:`Sequence` that yields after each child that succeeded within one tick.

    Yielding (RUNNING plus the wake-up signal) makes the sequence interruptible between
    children: a reactive parent re-checks its conditions before the next child starts.
    """

    __slots__ = ()
    _asynchronous = True


class SequenceWithMemory(MemoryControl):
    """A sequence that remembers its progress across failures and halts.

    * FAILURE: halt/reset the failed child and the ones after it, but keep the index:
      the next tick retries the failed child; earlier children are not re-run.
    * It always yields after a child that succeeded within one tick (not the last).
    * ``halt()`` keeps the index too (BT.CPP's choice), so after being halted it resumes
      at the same child.  The index returns to 0 only when every child has completed.
    """

    __slots__ = ()
    _tick_stores_status = True
    _next_on = SUCCESS
    _stop_on = FAILURE

    async def tick(self) -> Status:
        """Tick from the remembered child on (see the class docstring)."""
        children = self._children
        count = len(children)
        if self._status is IDLE:
            self._skipped = 0
        self._set_status(RUNNING)
        index = self._index
        while index < count:
            child = children[index]
            previous = child._status
            status = await child.execute_tick()
            if status is SUCCESS:
                index += 1
                self._index = index
                if previous is IDLE and index < count:
                    tree = self._tree
                    if tree is not None:  # BT.CPP: no yield for a node outside a tree
                        tree.wake()
                        return RUNNING
            elif status is RUNNING:
                self._index = index
                return RUNNING
            elif status is FAILURE:
                self._index = index
                for later in range(index, count):
                    await self.halt_child(later)
                self._set_status(FAILURE)
                return FAILURE
            elif status is SKIPPED:
                index += 1
                self._index = index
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
        self._set_status(SUCCESS)
        return SUCCESS

    async def halt(self) -> None:
        """Halt as every control does, but keep the index (BT.CPP's choice)."""
        await ControlNode.halt(self)


class ReactiveSequence(ReactiveControl):
    """A sequence that re-ticks every child from the first on each tick.

    Use it to keep checking conditions while a later child runs: when an earlier child
    fails, the running one is halted.

    * RUNNING child: halt every other child (a RUNNING later sibling is halted, earlier
      completed ones are reset so they run again next tick), return RUNNING.
    * FAILURE: halt/reset every child, return FAILURE.
    * SUCCESS: next child.  SKIPPED: reset that child (so it can be skipped again), next.

    Returns SUCCESS when every child succeeded, SKIPPED when every child was skipped.
    """

    __slots__ = ()
    _next_on = SUCCESS
    _stop_on = FAILURE
