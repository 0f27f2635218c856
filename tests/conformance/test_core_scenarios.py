"""Core-control scenarios that SEMANTICS.md confirms with BT.CPP traces not copied here.

Each scenario is a hand-written case run through the same harness and builder as the
golden ones; the expectation (per step: result, root ticks, leaf events) is what the
cited SEMANTICS.md rule says BT.CPP 4.8.2 does.
"""

from __future__ import annotations

from typing import Any

import pytest

from ._scenarios import make_case, run_core, summary

A = {"A": "action"}
AC = {"A": "action", "C": "condition"}

S, F, R = "SUCCESS", "FAILURE", "RUNNING"

SCENARIOS: dict[str, dict[str, Any]] = {
    # SEMANTICS 3, AsyncFallback [G: async_fallback_tick_exactly_once]: each yield is
    # visible as a RUNNING result of one root tick.
    "async_fallback_tick_exactly_once": {
        "xml": '<AsyncFallback><A name="a1"/><A name="a2"/><A name="a3"/></AsyncFallback>',
        "leaf_types": A,
        "leaves": {"a1": [F], "a2": [F], "a3": [S]},
        "steps": ["tick_exactly_once"] * 3,
        "expect": [(R, 1, ["a1=F"]), (R, 1, ["a2=F"]), (S, 1, ["a3=S"])],
    },
    # SEMANTICS 1.5, stale signal [G: stale_wakeup_extra_tick]: the yield of a
    # tick_exactly_once stays pending, so the next tick_once that returns RUNNING re-ticks.
    "stale_wakeup_extra_tick": {
        "xml": '<AsyncFallback><A name="a1"/><A name="a2"/></AsyncFallback>',
        "leaf_types": A,
        "leaves": {"a1": [F], "a2": [R]},
        "steps": ["tick_exactly_once", "tick_once", "tick_once"],
        "expect": [(R, 1, ["a1=F"]), (R, 2, ["a2=R", "a2=R"]), (R, 1, ["a2=R"])],
    },
    # SEMANTICS 3, SequenceWithMemory [G: sequence_with_memory_halted_keeps_index]:
    # halted by its reactive parent, it resumes at the same child (a1 is not re-run).
    "sequence_with_memory_halted_keeps_index": {
        "xml": (
            '<ReactiveSequence><C name="c"/>'
            '<SequenceWithMemory><A name="a1"/><A name="a2"/></SequenceWithMemory>'
            "</ReactiveSequence>"
        ),
        "leaf_types": AC,
        "leaves": {"c": [S, S, F, S], "a1": [S], "a2": [R]},
        "steps": ["tick_once"] * 3,
        "expect": [
            (R, 2, ["c=S", "a1=S", "c=S", "a2=R"]),
            (F, 1, ["c=F", "a2:halt"]),
            (R, 1, ["c=S", "a2=R"]),
        ],
    },
    # SEMANTICS 1.4 (haltTree) + 3, SequenceWithMemory: halt() keeps the index, so even
    # after halt_tree the next run resumes at the running child.
    "sequence_with_memory_halt_tree_keeps_index": {
        "xml": '<SequenceWithMemory><A name="a1"/><A name="a2"/></SequenceWithMemory>',
        "leaf_types": A,
        "leaves": {"a1": [S], "a2": [R]},
        "steps": ["tick_once", "halt_tree", "tick_once"],
        "expect": [(R, 2, ["a1=S", "a2=R"]), (None, 0, ["a2:halt"]), (R, 1, ["a2=R"])],
    },
    # SEMANTICS 3, Fallback: halt() resets the index (contrast with the case above).
    "fallback_halted_restarts": {
        "xml": (
            '<ReactiveSequence><C name="c"/>'
            '<Fallback><A name="a1"/><A name="a2"/></Fallback></ReactiveSequence>'
        ),
        "leaf_types": AC,
        "leaves": {"c": [S, F, S], "a1": [F], "a2": [R]},
        "steps": ["tick_once"] * 3,
        "expect": [
            (R, 1, ["c=S", "a1=F", "a2=R"]),
            (F, 1, ["c=F", "a2:halt"]),
            (R, 1, ["c=S", "a1=F", "a2=R"]),
        ],
    },
    # SEMANTICS 3, ReactiveSequence [G: reactive_sequence_earlier_child_running_halts_later]:
    # an earlier child going RUNNING halts the later RUNNING one, after its own on_start.
    "reactive_sequence_earlier_child_running_halts_later": {
        "xml": '<ReactiveSequence><A name="a1"/><A name="a2"/></ReactiveSequence>',
        "leaf_types": A,
        "leaves": {"a1": [S, R], "a2": [R]},
        "steps": ["tick_once"] * 3,
        "expect": [(R, 1, ["a1=S", "a2=R"]), (R, 1, ["a1=R", "a2:halt"]), (R, 1, ["a1=R"])],
    },
    # The same rule in ReactiveFallback.
    "reactive_fallback_earlier_child_running_halts_later": {
        "xml": '<ReactiveFallback><A name="a1"/><A name="a2"/></ReactiveFallback>',
        "leaf_types": A,
        "leaves": {"a1": [F, R], "a2": [R]},
        "steps": ["tick_once"] * 2,
        "expect": [(R, 1, ["a1=F", "a2=R"]), (R, 1, ["a1=R", "a2:halt"])],
    },
    # SEMANTICS 3, ReactiveFallback [G: reactive_fallback_reticks_failed_children].
    "reactive_fallback_reticks_failed_children": {
        "xml": '<ReactiveFallback><C name="c"/><A name="a"/></ReactiveFallback>',
        "leaf_types": AC,
        "leaves": {"c": [F], "a": [R, R, S]},
        "steps": ["tick_once"] * 4,
        "expect": [
            (R, 1, ["c=F", "a=R"]),
            (R, 1, ["c=F", "a=R"]),
            (S, 1, ["c=F", "a=S"]),
            (S, 1, ["c=F", "a=S"]),
        ],
    },
    # SEMANTICS 3, Fallback [G: fallback_running_child_no_reevaluation].
    "fallback_running_child_no_reevaluation": {
        "xml": '<Fallback><C name="c"/><A name="a"/></Fallback>',
        "leaf_types": AC,
        "leaves": {"c": [F], "a": [R, R, S]},
        "steps": ["tick_once"] * 4,
        "expect": [
            (R, 1, ["c=F", "a=R"]),
            (R, 1, ["a=R"]),
            (S, 1, ["a=S"]),
            (S, 1, ["c=F", "a=S"]),
        ],
    },
    # SEMANTICS 3, Fallback [G: nested_fallback_of_sequences]: the inner sequence resumes
    # at its running child; nothing before it is re-ticked.
    "nested_fallback_of_sequences": {
        "xml": (
            '<Fallback><Sequence><C name="c1"/><A name="a1"/></Sequence>'
            '<Sequence><C name="c2"/><A name="a2"/></Sequence></Fallback>'
        ),
        "leaf_types": AC,
        "leaves": {"c1": [F], "a1": [S], "c2": [S], "a2": [R, S]},
        "steps": ["tick_once"] * 2,
        "expect": [(R, 1, ["c1=F", "c2=S", "a2=R"]), (S, 1, ["a2=S"])],
    },
    # SEMANTICS 3, AsyncSequence [G: async_sequence_interrupted_by_reactive_parent]: the
    # condition is re-checked between children and aborts before a3.
    "async_sequence_interrupted_by_reactive_parent": {
        "xml": (
            '<ReactiveSequence><C name="c"/><AsyncSequence><A name="a1"/><A name="a2"/>'
            '<A name="a3"/></AsyncSequence></ReactiveSequence>'
        ),
        "leaf_types": AC,
        "leaves": {"c": [S, S, F], "a1": [S], "a2": [S], "a3": [S]},
        "steps": ["tick_once"],
        "expect": [(F, 3, ["c=S", "a1=S", "c=S", "a2=S", "c=F"])],
    },
    # SEMANTICS 3, seed question [G: seed_reactive_reactive_fallback]: ReactiveFallback
    # does not yield, so A2 runs in the same root tick and the condition is not re-checked.
    "seed_reactive_reactive_fallback": {
        "xml": (
            '<ReactiveSequence name="root"><IsRobotHungry name="hungry"/>'
            '<ReactiveFallback name="eat"><A name="A1"/><A name="A2"/><A name="A3"/>'
            "</ReactiveFallback></ReactiveSequence>"
        ),
        "leaf_types": {"A": "action", "IsRobotHungry": "condition"},
        "leaves": {
            "hungry": {"statuses": [S], "when_flag": {"a1_failed": F}},
            "A1": {"statuses": [F], "set_flag_on": {F: "a1_failed"}},
            "A2": [S],
            "A3": [S],
        },
        "steps": ["tick_once"] * 2,
        "expect": [(S, 1, ["hungry=S", "A1=F", "A2=S"]), (F, 1, ["hungry=F"])],
    },
    # SEMANTICS 1.5, tickWhileRunning: the yields are immediate re-ticks, the RUNNING
    # action makes the tree sleep: six root ticks, three sleeps.
    "tick_while_running_async_sequence": {
        "xml": (
            '<AsyncSequence><A name="a1"/><A name="a2"/><A name="a3"/><A name="a4"/>'
            "</AsyncSequence>"
        ),
        "leaf_types": A,
        "leaves": {"a1": [S], "a2": [R, R, S], "a3": [S], "a4": [R, S]},
        "steps": [{"op": "tick_while_running", "sleep_ms": 1}],
        "expect": [
            (S, 6, ["a1=S", "a2=R", "a2=R", "a2=S", "a3=S", "a4=R", "a4=S"]),
        ],
    },
}


def _a(text: str) -> str:
    name, _, status = text.partition("=")
    if not status:
        return text
    return f"{name}={ {'S': S, 'F': F, 'R': R}[status] }"


@pytest.mark.anyio
@pytest.mark.parametrize("name", sorted(SCENARIOS))
async def test_core_scenario(name: str) -> None:
    """The scenario's results, root ticks and leaf events are BT.CPP's (SEMANTICS.md)."""
    spec = SCENARIOS[name]
    case = make_case(
        spec["xml"],
        name=name,
        leaf_types=spec["leaf_types"],
        leaves=spec["leaves"],
        steps=spec["steps"],
    )
    trace = await run_core(case)
    assert trace["create_error"] is None
    expected = [
        (result, ticks, [_a(e) for e in events]) for result, ticks, events in spec["expect"]
    ]
    assert summary(trace) == expected
