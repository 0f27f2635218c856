"""Tests written the way aiobt's users write theirs: plain pytest-asyncio, no anyio marker.

A small robot: it drives to a goal while its battery is fine, then docks.  The tree is
built from the function forms and an Action subclass, entered with ``async with``, and
run with ``tick_while_running()``.
"""

from __future__ import annotations

import asyncio

import anyio
import pytest

import aiobt
from aiobt import Status


class Robot:
    """The world the nodes read and write."""

    def __init__(self) -> None:
        self.battery = 100
        self.position = 0
        self.docked = False
        self.motor_stopped = False
        self.driving = asyncio.Event()


class DriveTo(aiobt.Action):
    """Drives to *goal*, one step per loop iteration; stops the motor on the way out."""

    def __init__(self, robot: Robot, goal: int, *, forever: bool = False) -> None:
        super().__init__()
        self.robot = robot
        self.goal = goal
        self.forever = forever

    async def run(self) -> bool:
        self.robot.driving.set()
        try:
            if self.forever:
                await asyncio.Event().wait()
            while self.robot.position < self.goal:
                await asyncio.sleep(0)
                self.robot.position += 1
            return True
        finally:
            # Cleanup that awaits must be shielded: the halt's cancellation is
            # level-triggered (anyio), so an unshielded await here would be cancelled too.
            with anyio.CancelScope(shield=True):
                await asyncio.sleep(0)
                self.robot.motor_stopped = True


@aiobt.condition
def battery_ok(robot: Robot) -> bool:
    return robot.battery > 20


@aiobt.action
async def dock(robot: Robot) -> None:
    await asyncio.sleep(0)
    robot.docked = True


def robot_tree(robot: Robot, *, forever: bool = False) -> aiobt.Tree:
    """ReactiveSequence(battery_ok, Sequence(DriveTo, dock))."""
    return aiobt.Tree(
        aiobt.ReactiveSequence(
            battery_ok(robot=robot),
            aiobt.Sequence(DriveTo(robot, goal=5, forever=forever), dock(robot=robot), name="trip"),
            name="mission",
        )
    )


@pytest.mark.asyncio
async def test_mission_succeeds() -> None:
    """The robot drives to the goal and docks; the tree returns SUCCESS."""
    robot = Robot()
    tree = robot_tree(robot)
    async with tree:
        status = await tree.tick_while_running()
    assert status is Status.SUCCESS
    assert robot.position == 5
    assert robot.docked
    assert robot.motor_stopped
    assert all(node.status is Status.IDLE for node in tree.nodes)


@pytest.mark.asyncio
async def test_mission_transitions() -> None:
    """The observer sees the drive start and succeed before dock starts."""
    robot = Robot()
    tree = robot_tree(robot)
    seen: list[tuple[str, Status, Status]] = []
    tree.add_observer(lambda node, prev, new: seen.append((node.name, prev, new)))
    async with tree:
        assert await tree.tick_while_running() is Status.SUCCESS
    drive = [t for t in seen if t[0] == "DriveTo"]
    assert drive[:2] == [
        ("DriveTo", Status.IDLE, Status.RUNNING),
        ("DriveTo", Status.RUNNING, Status.SUCCESS),
    ]
    assert seen.index(("DriveTo", Status.RUNNING, Status.SUCCESS)) < seen.index(
        ("dock", Status.IDLE, Status.RUNNING)
    )
    assert seen[-1] == ("mission", Status.SUCCESS, Status.IDLE)


@pytest.mark.asyncio
async def test_low_battery_fails() -> None:
    """With a flat battery the mission fails at once and nothing moves."""
    robot = Robot()
    robot.battery = 5
    async with robot_tree(robot) as tree:
        assert await tree.tick_while_running() is Status.FAILURE
    assert robot.position == 0
    assert not robot.docked


@pytest.mark.asyncio
async def test_halting_a_long_drive_runs_its_cleanup() -> None:
    """Halting the tree cancels a drive that never ends; its finally stops the motor."""
    robot = Robot()
    tree = robot_tree(robot, forever=True)
    async with tree:
        ticking = asyncio.create_task(tree.tick_while_running())
        await robot.driving.wait()
        await tree.halt()
        assert robot.motor_stopped
        assert await ticking is Status.IDLE
    assert not robot.docked
    assert all(node.status is Status.IDLE for node in tree.nodes)


@pytest.mark.asyncio
async def test_battery_drop_interrupts_the_drive() -> None:
    """The battery dropping (and a wake-up) makes the reactive sequence cancel the drive."""
    robot = Robot()
    tree = robot_tree(robot, forever=True)
    async with tree:
        ticking = asyncio.create_task(tree.tick_while_running())
        await robot.driving.wait()
        robot.battery = 10
        tree.wake()
        assert await ticking is Status.FAILURE
        assert robot.motor_stopped
    assert not robot.docked


@pytest.mark.asyncio
async def test_timeout_around_the_tree() -> None:
    """asyncio.timeout around the tree cancels the drive and still runs its cleanup."""
    robot = Robot()
    tree = robot_tree(robot, forever=True)
    before = len(asyncio.all_tasks())

    async def expire_once_driving(timeout: asyncio.Timeout) -> None:
        await robot.driving.wait()
        timeout.reschedule(asyncio.get_running_loop().time())

    expiries: list[asyncio.Task[None]] = []

    async def run_with_timeout() -> None:
        async with asyncio.timeout(None) as timeout, tree:
            expiries.append(asyncio.create_task(expire_once_driving(timeout)))
            await tree.tick_while_running()

    with pytest.raises(TimeoutError):
        await run_with_timeout()
    await expiries[0]
    assert robot.motor_stopped
    assert len(asyncio.all_tasks()) == before
