"""A small, test-only builder: a case's BT.CPP XML -> aiobt nodes, core controls only.

It exists so that the core engine can be checked against BT.CPP's traces before aiobt has
its own XML loader; it is not that loader.  It supports one ``<BehaviorTree>`` made of
the seven core controls (Sequence, AsyncSequence, SequenceWithMemory, ReactiveSequence,
Fallback, AsyncFallback, ReactiveFallback) and the case's scripted leaf types, with no
attribute but ``name``.  Anything else makes the case *unsupported*
(:func:`unsupported_reason` says why; :func:`build_root` raises :class:`UnsupportedCase`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from typing import Any

import aiobt

from ._harness import CASE_FORMAT, LEAF_KINDS, case_names, load_case, normalized_steps

__all__ = [
    "CONTROLS",
    "SUPPORTED_OPS",
    "UnsupportedCase",
    "build_root",
    "supported_case_names",
    "unsupported_reason",
]

CONTROLS: dict[str, type[aiobt.ControlNode]] = {
    "Sequence": aiobt.Sequence,
    "AsyncSequence": aiobt.AsyncSequence,
    "SequenceWithMemory": aiobt.SequenceWithMemory,
    "ReactiveSequence": aiobt.ReactiveSequence,
    "Fallback": aiobt.Fallback,
    "AsyncFallback": aiobt.AsyncFallback,
    "ReactiveFallback": aiobt.ReactiveFallback,
}

SUPPORTED_OPS = frozenset(
    {
        "tick_once",
        "tick_exactly_once",
        "tick_while_running",
        "tick_once_native",
        "halt_tree",
        "sleep",
        "set_flag",
    }
)
_ROOT_ATTRIBUTES = frozenset({"BTCPP_format", "main_tree_to_execute"})


class UnsupportedCase(Exception):
    """The case needs more than this builder supports (the message says what)."""


def _tree_element(case: Mapping[str, Any]) -> ET.Element:
    """The single ``<BehaviorTree>``'s root node element, or raise UnsupportedCase."""
    if case.get("format") != CASE_FORMAT:
        raise UnsupportedCase(f"format {case.get('format')!r} is not {CASE_FORMAT!r}")
    if case.get("blackboard_init"):
        raise UnsupportedCase("blackboard_init: aiobt has no blackboard yet")
    if case.get("observe_blackboard") is not None:
        raise UnsupportedCase("observe_blackboard: aiobt has no blackboard yet")
    for kind in dict(case.get("leaf_types") or {}).values():
        if kind not in LEAF_KINDS:
            raise UnsupportedCase(f"leaf kind {kind!r}")
    try:
        steps = normalized_steps(case)
    except ValueError as exc:
        raise UnsupportedCase(f"malformed steps: {exc}") from None
    for step in steps:
        if step["op"] not in SUPPORTED_OPS:
            raise UnsupportedCase(f"step op {step['op']!r}")
    try:
        root = ET.fromstring(case["xml"])
    except (KeyError, ET.ParseError) as exc:
        raise UnsupportedCase(f"no parsable xml: {exc}") from None
    if root.tag != "root" or root.get("BTCPP_format") != "4":
        raise UnsupportedCase('the XML root is not <root BTCPP_format="4">')
    extra = set(root.attrib) - _ROOT_ATTRIBUTES
    if extra:
        raise UnsupportedCase(f"attributes {sorted(extra)} on <root>")
    children = list(root)
    if len(children) != 1 or children[0].tag != "BehaviorTree":
        tags = [child.tag for child in children]
        raise UnsupportedCase(f"<root> holds {tags}, not exactly one <BehaviorTree>")
    tree = children[0]
    wanted = case.get("main_tree") or root.get("main_tree_to_execute")
    if wanted is not None and tree.get("ID") != wanted:
        raise UnsupportedCase(f"main tree {wanted!r} is not the only tree {tree.get('ID')!r}")
    extra = set(tree.attrib) - {"ID"}
    if extra:
        raise UnsupportedCase(f"attributes {sorted(extra)} on <BehaviorTree>")
    nodes = list(tree)
    if len(nodes) != 1:
        raise UnsupportedCase(f"<BehaviorTree> holds {len(nodes)} root nodes, not one")
    return nodes[0]


def _check(element: ET.Element, leaf_types: Mapping[str, str]) -> None:
    tag = element.tag
    if tag in leaf_types and tag in CONTROLS:
        raise UnsupportedCase(f"leaf type {tag!r} shadows a control")
    if tag not in leaf_types and tag not in CONTROLS:
        raise UnsupportedCase(f"node ID {tag!r}")
    extra = set(element.attrib) - {"name"}
    if extra:
        raise UnsupportedCase(f"attributes {sorted(extra)} on <{tag}>")
    if (element.text or "").strip():
        raise UnsupportedCase(f"text inside <{tag}>")
    children = list(element)
    if tag in leaf_types and children:
        raise UnsupportedCase(f"the leaf <{tag}> has children")
    if tag in CONTROLS and not children:
        # BT.CPP's XML validator rejects it (a create_error): the real loader's job.
        raise UnsupportedCase(f"the control <{tag}> has no children")
    for child in children:
        if (child.tail or "").strip():
            raise UnsupportedCase(f"text after <{child.tag}>")
        _check(child, leaf_types)


def unsupported_reason(case: Mapping[str, Any]) -> str | None:
    """Why this builder cannot build *case*, or None if it can."""
    try:
        element = _tree_element(case)
        _check(element, dict(case.get("leaf_types") or {}))
    except UnsupportedCase as exc:
        return str(exc)
    return None


def build_root(
    case: Mapping[str, Any], leaf_types: Mapping[str, type[aiobt.LeafNode]]
) -> aiobt.Node:
    """Build the case's tree from *leaf_types* (type name -> scripted leaf class).

    Raises:
        UnsupportedCase: the case needs more than this builder supports.
    """
    element = _tree_element(case)
    _check(element, dict(case.get("leaf_types") or {}))
    return _build(element, leaf_types)


def _build(element: ET.Element, leaf_types: Mapping[str, type[aiobt.LeafNode]]) -> aiobt.Node:
    name = element.get("name")  # None: aiobt's default name is the node ID, as in BT.CPP
    leaf = leaf_types.get(element.tag)
    if leaf is not None:
        return leaf(name=name)
    children = [_build(child, leaf_types) for child in element]
    return CONTROLS[element.tag](*children, name=name)


def supported_case_names() -> list[str]:
    """The copied cases (``tests/conformance/cases``) this builder supports, sorted."""
    return [name for name in case_names() if unsupported_reason(load_case(name)) is None]
