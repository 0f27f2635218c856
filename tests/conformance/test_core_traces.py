"""The core engine against BehaviorTree.CPP 4.8.2's own traces (``golden/``).

Every copied case that the small core builder can build (core controls and scripted
leaves only) runs on aiobt, on asyncio and on trio, and its trace must equal BT.CPP's at
level ``full`` (``leaf`` for timing-dependent cases), as FORMAT.md defines the levels.
"""

from __future__ import annotations

from typing import Any

import pytest

from ._core_builder import build_root, supported_case_names, unsupported_reason
from ._harness import (
    GOLDEN_DIR,
    case_names,
    compare_traces,
    load_case,
    load_golden,
    run_case,
)

SUPPORTED = supported_case_names()


async def _run(name: str) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    case = load_case(name)
    trace = await run_case(case, lambda leaf_types: build_root(case, leaf_types))
    return case, trace, load_golden(name)


@pytest.mark.anyio
@pytest.mark.parametrize("name", SUPPORTED)
async def test_core_trace_matches_golden(name: str) -> None:
    """aiobt's trace of the case equals BT.CPP's golden trace at the case's level."""
    case, trace, golden = await _run(name)
    level = "leaf" if case.get("timing_dependent") else "full"
    diff = compare_traces(trace, golden, level)
    assert not diff, f"{name}: aiobt differs from BT.CPP at level {level!r}:\n" + "\n".join(diff)


@pytest.mark.anyio
@pytest.mark.parametrize("name", SUPPORTED)
async def test_core_trace_structure_matches_golden(name: str) -> None:
    """The node table and each segment's kind and woken/woke flags equal BT.CPP's."""
    case, trace, golden = await _run(name)
    assert trace["nodes"] == golden["nodes"]
    if case.get("timing_dependent"):
        return  # where the timers fire is not reproducible
    assert (trace["create_error"] is None) == (golden["create_error"] is None)

    def shape(steps: list[dict[str, Any]]) -> list[list[tuple[Any, ...]]]:
        return [
            [(seg["kind"], seg["woken"], seg.get("woke")) for seg in step["segments"]]
            for step in steps
        ]

    assert shape(trace["steps"]) == shape(golden["steps"])


def test_supported_set_does_not_shrink() -> None:
    """The builder supports the seed cases and at least 12 cases in all."""
    assert "seed_reactive_async_fallback" in SUPPORTED
    assert "seed_reactive_sync_fallback" in SUPPORTED
    assert len(SUPPORTED) >= 12, SUPPORTED


def test_every_case_has_a_golden_trace() -> None:
    """Each copied case file has BT.CPP's trace next to it, and no golden is orphaned."""
    goldens = sorted(path.stem for path in GOLDEN_DIR.glob("*.json"))
    assert case_names() == goldens
    for name in case_names():
        assert load_golden(name)["case"] == load_case(name)["name"] == name


def test_unsupported_cases_say_why() -> None:
    """Every case outside the supported set has a reason, and the reasons are the expected."""
    reasons = {name: unsupported_reason(load_case(name)) for name in case_names()}
    assert sorted(name for name, reason in reasons.items() if reason is None) == SUPPORTED
    assert reasons["create_error_trycatch_not_in_4_8"] == "node ID 'TryCatch'"
    assert reasons["create_error_undeclared_port_on_leaf"] == "attributes ['foo'] on <A>"
    assert reasons["sequence_all_skipped"] == "attributes ['_skipIf'] on <A>"
    assert reasons["switch2"] == "blackboard_init: aiobt has no blackboard yet"
    assert reasons["subtree_autoremap"] == "observe_blackboard: aiobt has no blackboard yet"
    assert reasons["create_error_control_without_children"] == (
        "the control <Sequence> has no children"
    )
