"""A small, safe XML reader: elements with their line numbers, and no entities.

The standard library's parsers expand entities defined in a DTD (the "billion laughs"
bomb) and may fetch external ones.  BT.CPP files never need a DTD, so this reader,
built on expat directly (as defusedxml is), refuses any DOCTYPE, entity declaration or
external entity outright, before anything is expanded.  It also keeps each element's
line, which every load-time error reports, and bounds the nesting depth.
"""

from __future__ import annotations

from xml.parsers import expat

from ._exceptions import TreeDefinitionError
from ._node import MAX_DEPTH as NODE_MAX_DEPTH

__all__ = ["MAX_DEPTH", "Element", "XmlError", "parse_xml"]

MAX_DEPTH = NODE_MAX_DEPTH
"""The deepest element nesting accepted (BT.CPP 4.9+ has the same limit)."""


class XmlError(TreeDefinitionError):
    """An XML document is malformed, or uses a feature aiobt refuses (DTDs, entities)."""


class Element:
    """One XML element: tag, attributes in document order, children, and where it is."""

    __slots__ = ("attributes", "children", "line", "source", "tag")

    def __init__(
        self,
        tag: str,
        attributes: dict[str, str],
        source: str,
        line: int,
        children: list[Element] | None = None,
    ) -> None:
        self.tag = tag
        self.attributes = attributes
        self.source = source
        self.line = line
        self.children: list[Element] = [] if children is None else children

    def where(self) -> str:
        """``"file.xml, line 12"``."""
        return f"{self.source}, line {self.line}"

    def __repr__(self) -> str:
        return f"Element({self.tag!r}, {self.attributes!r}, {self.where()!r})"


class _Refused(Exception):
    def __init__(self, message: str, line: int) -> None:
        super().__init__(message)
        self.line = line


def parse_xml(text: str | bytes, source: str = "<string>") -> Element:
    """Parse *text* and return its root element.

    Raises:
        XmlError: the text is not well-formed XML, has a DTD or entity declarations,
            or nests elements deeper than :data:`MAX_DEPTH`.
    """
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    roots: list[Element] = []
    # The children lists of the open elements, innermost last (the document's first).
    stack: list[list[Element]] = [roots]
    push = stack.append

    def refuse(what: str) -> None:
        raise _Refused(
            f"{what} are not allowed in a behavior tree file (they can expand to huge "
            "documents or read other files); remove the DOCTYPE",
            parser.CurrentLineNumber,
        )

    def start(tag: str, attributes: dict[str, str]) -> None:
        if len(stack) > MAX_DEPTH:
            raise _Refused(
                f"elements are nested deeper than {MAX_DEPTH} levels; split the tree into SubTrees",
                parser.CurrentLineNumber,
            )
        children: list[Element] = []
        stack[-1].append(Element(tag, attributes, source, parser.CurrentLineNumber, children))
        push(children)

    def end(tag: str) -> None:
        stack.pop()

    def doctype(*args: object) -> None:
        refuse("DTDs (<!DOCTYPE ...>)")

    def entity(*args: object) -> None:
        refuse("entity declarations")

    def external(*args: object) -> int:
        refuse("external entities")
        return 0  # pragma: no cover - refuse() raises

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    parser.UnparsedEntityDeclHandler = entity
    parser.ExternalEntityRefHandler = external
    try:
        parser.Parse(text, True)
    except UnicodeEncodeError as exc:  # a lone surrogate in a str cannot go to expat
        raise XmlError(
            f"{source}: the text is not valid Unicode ({exc.reason} at position {exc.start})",
            source=source,
        ) from None
    except _Refused as exc:
        raise XmlError(f"{source}, line {exc.line}: {exc}", source=source, line=exc.line) from None
    except expat.ExpatError as exc:
        message = expat.ErrorString(exc.code) if exc.code is not None else str(exc)
        raise XmlError(
            f"{source}, line {exc.lineno}, column {exc.offset + 1}: malformed XML: {message}",
            source=source,
            line=exc.lineno,
        ) from None
    except RecursionError:  # pragma: no cover - bounded by MAX_DEPTH
        raise XmlError(f"{source}: the document nests too deeply", source=source) from None
    if not roots:  # pragma: no cover - expat reports "no element found" first
        raise XmlError(f"{source}: the document has no root element", source=source)
    return roots[0]
