"""tick_until, no_leaked_tasks and the TreeRunner."""

from __future__ import annotations

import asyncio

import anyio
import anyio.abc
import pytest

import aiobt
from aiobt import Status
from aiobt.testing import (
    Recorder,
    ScriptedAction,
    ScriptedAsyncAction,
    ScriptedCondition,
    TreeRunner,
    no_leaked_tasks,
    tick_until,
)

pytestmark = pytest.mark.anyio

RUNNING, SUCCESS, FAILURE = Status.RUNNING, Status.SUCCESS, Status.FAILURE


# -- tick_until -------------------------------------------------------------------------


async def test_tick_until_checks_after_every_root_tick() -> None:
    counter = ScriptedAction("count", [RUNNING, RUNNING, RUNNING, SUCCESS])
    async with aiobt.Tree(counter) as tree:
        status = await tick_until(tree, lambda: counter.ticks == 2)
        assert (status, tree.root_ticks) == (RUNNING, 2)
        # A completed root is reset at once: look at what the node did, not its status.
        status = await tick_until(tree, lambda: counter.ticks == 4)
    assert (status, tree.root_ticks) == (SUCCESS, 4)


async def test_tick_until_sleeps_until_the_tree_is_woken() -> None:
    """Between ticks it waits for the wake-up signal, as tick_while_running does."""
    move = ScriptedAsyncAction("move", [SUCCESS], blocking=True)
    tree = aiobt.Tree(aiobt.Sequence(move, aiobt.Script(code="done := true")))

    async def release_when_started() -> None:
        await move.wait_started()
        move.release()

    async with tree, anyio.create_task_group() as tasks:
        tasks.start_soon(release_when_started)
        status = await tick_until(tree, lambda: tree.blackboard.get("done", False))
    assert status is SUCCESS
    assert tree.root_ticks == 2  # the start, then the tick the finished task woke


async def test_tick_until_starts_a_completed_tree_again() -> None:
    """The root completes (and is reset) twice before the condition succeeds."""
    recorder = Recorder()
    check = ScriptedCondition("check", [False, False, True])
    async with recorder.attach(aiobt.Tree(check)) as tree:
        status = await tick_until(tree, lambda: recorder.results().get("check") is SUCCESS)
    assert (status, tree.root_ticks) == (SUCCESS, 3)


async def test_tick_until_gives_up_after_max_ticks() -> None:
    def door_is_open() -> bool:
        return False

    tree = aiobt.Tree(aiobt.Sequence(ScriptedCondition("door", [False]), name="enter"))
    async with tree:
        with pytest.raises(AssertionError) as caught:
            await tick_until(tree, door_is_open, max_ticks=5)
    message = str(caught.value)
    assert "door_is_open was still false after 5 root ticks" in message
    assert "(the root last returned FAILURE)" in message
    assert message.endswith("enter (Sequence): IDLE\n  door (ScriptedCondition): IDLE")
    assert tree.root_ticks == 5
    with pytest.raises(ValueError, match="max_ticks"):
        await tick_until(tree, door_is_open, max_ticks=0)


async def test_tick_until_polls_with_max_sleep() -> None:
    """A predicate about the outside world: max_sleep bounds each wait."""
    waiting = ScriptedAction("wait", [RUNNING], wake=False)
    outside = {"ready": False}

    async def get_ready() -> None:
        await anyio.wait_all_tasks_blocked()
        outside["ready"] = True

    async with aiobt.Tree(waiting) as tree, anyio.create_task_group() as tasks:
        tasks.start_soon(get_ready)
        assert await tick_until(tree, lambda: outside["ready"], max_sleep=0.001) is RUNNING
    assert tree.root_ticks >= 2


# -- no_leaked_tasks --------------------------------------------------------------------


class StartsHelper(aiobt.SyncAction):
    """Starts a helper task in a task group it was given, which outlives the tree."""

    def __init__(self, tasks: anyio.abc.TaskGroup) -> None:
        super().__init__(name="starts_helper")
        self.tasks = tasks

    def run(self) -> None:
        self.tasks.start_soon(anyio.sleep_forever, name="helper")


async def test_a_task_left_running_is_reported() -> None:
    async with anyio.create_task_group() as outside:
        tree = aiobt.Tree(StartsHelper(outside))
        with pytest.raises(AssertionError) as caught:
            async with no_leaked_tasks("the mission"), tree:
                assert await tree.tick_once() is SUCCESS
        await anyio.wait_all_tasks_blocked()  # the helper has started (no "never awaited")
        outside.cancel_scope.cancel()
    message = str(caught.value)
    assert message.startswith("1 task(s) started in the mission still run after it ended")
    assert "helper (" in message
    assert "sleep_forever" in message


@pytest.mark.parametrize("anyio_backend", ["asyncio"])
async def test_a_leaked_asyncio_task_is_cancelled() -> None:
    leaked: list[asyncio.Task[None]] = []

    @aiobt.action
    def spawn() -> None:
        leaked.append(asyncio.get_running_loop().create_task(asyncio.sleep(3600), name="orphan"))

    tree = aiobt.Tree(spawn())
    with pytest.raises(AssertionError, match=r"\(they were cancelled\):\n  orphan \(sleep\)"):
        async with no_leaked_tasks(), tree:
            await tree.tick_once()
    await asyncio.sleep(0)
    assert leaked[0].cancelled()


async def test_tasks_that_end_with_the_block_are_fine() -> None:
    move = ScriptedAsyncAction("move", [SUCCESS], blocking=True)
    tree = aiobt.Tree(move)
    async with no_leaked_tasks(), tree:
        assert await tree.tick_once() is RUNNING
        await move.wait_started()  # its task is still running when the tree is left


async def test_an_error_in_the_block_is_not_hidden_by_a_leak() -> None:
    async def fail_after_leaking(tree: aiobt.Tree) -> None:
        async with no_leaked_tasks(), tree:
            await tree.tick_once()
            await anyio.wait_all_tasks_blocked()  # the helper has started, and leaks
            raise KeyError("the real problem")

    async with anyio.create_task_group() as outside:
        with pytest.raises(KeyError, match="the real problem"):
            await fail_after_leaking(aiobt.Tree(StartsHelper(outside)))
        await anyio.wait_all_tasks_blocked()  # the helper has started (no "never awaited")
        outside.cancel_scope.cancel()


# -- TreeRunner -------------------------------------------------------------------------


async def test_runner_runs_records_and_remembers_trees() -> None:
    recorder = Recorder()
    runner = TreeRunner(recorder)
    tree = aiobt.Tree(aiobt.Sequence(ScriptedAsyncAction("move"), name="main"))
    assert await runner.run(tree) is SUCCESS
    assert await runner.run(tree) is SUCCESS  # a tree can be run again; recorded once
    assert runner.trees == [tree]
    assert recorder.lines(only="move").count("main/move: IDLE -> RUNNING") == 2
    runner.check_stopped()


async def test_runner_context_enters_and_leaves_the_tree() -> None:
    runner = TreeRunner()
    tree = aiobt.Tree(ScriptedAsyncAction("move", blocking=True))
    async with runner(tree) as entered:
        assert entered is tree
        assert tree.running
        assert await tree.tick_once() is RUNNING
        with pytest.raises(AssertionError, match="still running after the test: move"):
            runner.check_stopped()
    assert not tree.running
    runner.check_stopped()


async def test_runner_fails_when_a_tree_leaks_a_task() -> None:
    async with anyio.create_task_group() as outside:
        tree = aiobt.Tree(StartsHelper(outside), name="leaky")
        with pytest.raises(AssertionError, match="started in tree 'leaky' still run"):
            await TreeRunner().run(tree)
        await anyio.wait_all_tasks_blocked()  # the helper has started (no "never awaited")
        outside.cancel_scope.cancel()
