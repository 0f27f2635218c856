"""A hungry robot looks for food, and a snack makes it stop halfway.

The tree is the AsyncFallback example of BehaviorTree.CPP's documentation::

    ReactiveSequence
    ├── is_robot_hungry                  re-checked on every tick
    └── AsyncFallback                    tries one strategy after another
        ├── find_food_in_backpack        instant: the backpack is empty (FAILURE)
        ├── find_nearby_restaurant       0.5 s: the restaurant is closed (FAILURE)
        └── order_food_delivery          3 s: halted when a snack arrives at 1 s

In the output, tick 2 follows tick 1 at once: the AsyncFallback yielded after the
backpack failed, so is_robot_hungry was checked again before the restaurant.  Between
ticks the tree sleeps until an action ends or the snack task calls ``tree.wake()``.

Run it with ``uv run python examples/hungry_robot.py [--backend trio]``.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import anyio

import aiobt


@dataclass
class Robot:
    hungry: bool = True


@aiobt.condition
def is_robot_hungry(robot: Robot) -> bool:
    return robot.hungry


@aiobt.action
def find_food_in_backpack() -> bool:
    # A plain function: a SyncAction that fails within its tick.  The AsyncFallback then
    # yields (returns RUNNING and wakes the tree), so is_robot_hungry is checked again
    # before the next strategy starts.
    print("                  backpack: only crumbs")
    return False


@aiobt.action
async def find_nearby_restaurant() -> bool:
    # An async def: an Action, run as a task of the tree while the tree keeps ticking.
    print("                  restaurant: walking there...")
    await anyio.sleep(0.5)
    print("                  restaurant: closed")
    return False


@aiobt.action
async def order_food_delivery() -> None:
    print("                  delivery: ordering...")
    try:
        await anyio.sleep(3)  # the courier is slow; the snack arrives first
        print("                  delivery: food arrived")
    except anyio.get_cancelled_exc_class():
        # Halting the node cancels this task.  Cleanup is ordinary code and may await
        # (shielded, so it runs to the end); the halt waits for it.  Never swallow the
        # cancellation: re-raise it.
        print("                  delivery: cancelled, calling the order off")
        with anyio.CancelScope(shield=True):
            await anyio.sleep(0.05)
        print("                  delivery: order called off")
        raise


async def snack_arrives(robot: Robot, tree: aiobt.Tree, after: float) -> None:
    """Another task: it feeds the robot, then wakes the tree so that it ticks now."""
    await anyio.sleep(after)
    print("                  snack: a snack arrives, the robot is not hungry any more")
    robot.hungry = False
    tree.wake()  # the tree sleeps until woken: no polling


def print_transitions(tree: aiobt.Tree) -> None:
    """Print every status change as it happens: time, root tick, node path, PREV -> NEW."""
    start = anyio.current_time()

    def observer(node: aiobt.Node, previous: aiobt.Status, new: aiobt.Status) -> None:
        elapsed = anyio.current_time() - start
        print(f"[{elapsed:.3f}s] tick {tree.root_ticks}  {node.path:<53} {previous} -> {new}")

    tree.add_observer(observer)


async def main() -> None:
    robot = Robot()
    tree = aiobt.Tree(
        aiobt.ReactiveSequence(
            is_robot_hungry(robot=robot),
            aiobt.AsyncFallback(
                find_food_in_backpack(),
                find_nearby_restaurant(),
                order_food_delivery(),
            ),
        )
    )
    print_transitions(tree)
    async with tree, anyio.create_task_group() as task_group:
        task_group.start_soon(snack_arrives, robot, tree, 1.0)
        # Tick, then sleep until something wakes the tree, until the root completes.
        # FAILURE here means "stopped early": the robot is no longer hungry.
        status = await tree.tick_while_running()
        task_group.cancel_scope.cancel()
    print(f"result: {status} after {tree.root_ticks} root ticks (hungry: {robot.hungry})")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="A hungry robot and an AsyncFallback.")
    parser.add_argument("--backend", choices=["asyncio", "trio"], default="asyncio")
    anyio.run(main, backend=parser.parse_args().backend)
