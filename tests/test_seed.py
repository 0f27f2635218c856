"""The seed document's three fallbacks, run on the seed's tree.

``ReactiveSequence(IsRobotHungry, X(FindFoodInBackpack, FindNearbyRestaurant,
OrderFoodDelivery))`` where X is Fallback, AsyncFallback or ReactiveFallback.  Only
AsyncFallback yields between children, so only there the ReactiveSequence re-checks
IsRobotHungry before FindNearbyRestaurant would start.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import anyio
import pytest

import aiobt
from aiobt import Status

pytestmark = pytest.mark.anyio


@dataclass
class Robot:
    """The world the robot's nodes read and write."""

    hungry: bool = True
    backpack_checked: anyio.Event = field(default_factory=anyio.Event)
    started: list[str] = field(default_factory=list)  # leaves that went IDLE -> RUNNING
    cancelled: list[str] = field(default_factory=list)


class IsRobotHungry(aiobt.Condition):
    """SUCCESS while the robot is hungry."""

    def __init__(self, robot: Robot) -> None:
        super().__init__()
        self.robot = robot

    def check(self) -> bool:
        return self.robot.hungry


class FindFoodInBackpack(aiobt.SyncAction):
    """Fails at once (the backpack is empty), without awaiting anything."""

    def __init__(self, robot: Robot, *, eats_snack: bool) -> None:
        super().__init__()
        self.robot = robot
        self.eats_snack = eats_snack

    def run(self) -> bool:
        if self.eats_snack:  # finding crumbs is enough: the condition turns FAILURE
            self.robot.hungry = False
        self.robot.backpack_checked.set()
        return False


class Errand(aiobt.Action):
    """A long errand: records that it started and whether it was cancelled."""

    def __init__(self, robot: Robot, *, name: str) -> None:
        super().__init__(name=name)
        self.robot = robot

    async def run(self) -> bool:
        try:
            await anyio.sleep(0.01)
        except anyio.get_cancelled_exc_class():
            self.robot.cancelled.append(self.name)
            raise
        self.robot.hungry = False
        return True


def seed_tree(robot: Robot, fallback: type[aiobt.ControlNode], *, eats_snack: bool) -> aiobt.Tree:
    """The seed's tree with the given fallback type in the middle."""
    tree = aiobt.Tree(
        aiobt.ReactiveSequence(
            IsRobotHungry(robot),
            fallback(
                FindFoodInBackpack(robot, eats_snack=eats_snack),
                Errand(robot, name="FindNearbyRestaurant"),
                Errand(robot, name="OrderFoodDelivery"),
                name="eat",
            ),
            name="root",
        )
    )

    def record_starts(node: aiobt.Node, previous: Status, new: Status) -> None:
        if isinstance(node, aiobt.LeafNode) and new is Status.RUNNING:
            robot.started.append(node.name)

    tree.add_observer(record_starts)
    return tree


class TestConditionTurnsFailureWhenBackpackFails:
    """FindFoodInBackpack itself makes the robot not hungry, as in the seed's example."""

    async def test_async_fallback_is_interrupted_between_children(self) -> None:
        """AsyncFallback yields; IsRobotHungry fails; FindNearbyRestaurant never starts."""
        robot = Robot()
        async with seed_tree(robot, aiobt.AsyncFallback, eats_snack=True) as tree:
            result = await tree.tick_once()
        assert result is Status.FAILURE
        assert robot.started == ["FindFoodInBackpack"]
        assert tree.root_ticks == 2  # the yield, then the re-tick that sees FAILURE

    async def test_async_fallback_yield_is_visible_with_tick_exactly_once(self) -> None:
        """With tick_exactly_once the yield shows as RUNNING, then the next tick interrupts."""
        robot = Robot()
        async with seed_tree(robot, aiobt.AsyncFallback, eats_snack=True) as tree:
            assert await tree.tick_exactly_once() is Status.RUNNING
            assert await tree.tick_exactly_once() is Status.FAILURE
        assert robot.started == ["FindFoodInBackpack"]

    @pytest.mark.parametrize("fallback", [aiobt.Fallback, aiobt.ReactiveFallback])
    async def test_sync_fallbacks_are_not_interrupted(
        self, fallback: type[aiobt.ControlNode]
    ) -> None:
        """Fallback and ReactiveFallback start FindNearbyRestaurant in the same tick."""
        robot = Robot()
        async with seed_tree(robot, fallback, eats_snack=True) as tree:
            assert await tree.tick_once() is Status.RUNNING
            assert robot.started == ["FindFoodInBackpack", "FindNearbyRestaurant"]
            assert tree.root_ticks == 1
            await anyio.wait_all_tasks_blocked()  # the errand's task is now sleeping
            # The next tick re-checks IsRobotHungry, which now fails, so the
            # ReactiveSequence halts (cancels) the running errand.
            assert await tree.tick_once() is Status.FAILURE
        assert robot.cancelled == ["FindNearbyRestaurant"]


async def snack_watcher(robot: Robot) -> None:
    """A task outside the tree: once the backpack was checked, a snack arrives."""
    await robot.backpack_checked.wait()
    robot.hungry = False


class TestAnotherTaskMakesTheRobotNotHungry:
    """Only AsyncFallback's pass through the event loop lets another task act in between."""

    REPEAT = 50  # trio runs ready tasks in a random order: show it holds every time

    async def test_async_fallback_lets_the_other_task_run_first(self) -> None:
        """The watcher task runs before FindNearbyRestaurant would start, every time."""
        for _ in range(self.REPEAT):
            robot = Robot()
            async with anyio.create_task_group() as tg:
                tg.start_soon(snack_watcher, robot)
                await anyio.wait_all_tasks_blocked()
                async with seed_tree(robot, aiobt.AsyncFallback, eats_snack=False) as tree:
                    result = await tree.tick_once()
            assert result is Status.FAILURE
            assert robot.started == ["FindFoodInBackpack"]

    async def test_tick_while_running_behaves_the_same(self) -> None:
        """The same holds when the tree is driven by tick_while_running()."""
        for _ in range(self.REPEAT):
            robot = Robot()
            async with anyio.create_task_group() as tg:
                tg.start_soon(snack_watcher, robot)
                await anyio.wait_all_tasks_blocked()
                async with seed_tree(robot, aiobt.AsyncFallback, eats_snack=False) as tree:
                    result = await tree.tick_while_running()
            assert result is Status.FAILURE
            assert robot.started == ["FindFoodInBackpack"]

    async def test_plain_fallback_gives_the_other_task_no_chance(self) -> None:
        """Fallback starts FindNearbyRestaurant before the watcher task can run."""
        robot = Robot()
        async with anyio.create_task_group() as tg:
            tg.start_soon(snack_watcher, robot)
            await anyio.wait_all_tasks_blocked()
            async with seed_tree(robot, aiobt.Fallback, eats_snack=False) as tree:
                assert await tree.tick_once() is Status.RUNNING
                assert robot.started == ["FindFoodInBackpack", "FindNearbyRestaurant"]
                await anyio.wait_all_tasks_blocked()  # the watcher runs only now
                result = await tree.tick_once()
        # The next tick saw the robot not hungry and halted the running errand.
        assert result is Status.FAILURE
        assert robot.cancelled == ["FindNearbyRestaurant"]
