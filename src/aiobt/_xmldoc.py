"""A small, safe XML reader: elements that know their line, and no entities.

The standard library's parsers expand entities defined in a DTD (the "billion laughs"
bomb) and may fetch external ones.  BT.CPP files never need a DTD, so this reader
refuses any DOCTYPE, entity declaration or external entity outright, before anything
is expanded.  It also bounds the nesting depth, and every element can say which line
it starts on, which every load-time error reports.

Two parsers, one result:

* the common case, a ``str`` with neither ``<!DOCTYPE`` nor ``<!ENTITY`` (so no DTD,
  hence no entity can be declared) and no namespace (``xmlns``, ``xml:``), is parsed by
  the C-accelerated :class:`xml.etree.ElementTree.XMLParser`, which runs no Python code
  per element.  It keeps no line numbers: an element knows only its position in
  document order, and the first time a line is asked for (to report an error), the
  text is parsed again by the safe parser below, whose start tags come in the same order;
* anything else (a DTD, which is then refused; bytes; namespaces; a malformed document;
  one nested too deeply) goes through expat directly, as defusedxml does, with Python
  handlers that refuse DTDs and entities and record each element's line.  Whatever the
  fast parser rejects is parsed again this way, so the errors (and their lines) are
  exactly this parser's.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Generator, Iterator
from itertools import chain
from operator import itemgetter
from typing import TYPE_CHECKING, SupportsIndex, cast, overload
from xml.parsers import expat

from ._exceptions import TreeDefinitionError
from ._node import MAX_DEPTH as NODE_MAX_DEPTH

__all__ = ["MAX_DEPTH", "Element", "XmlError", "parse_xml"]

MAX_DEPTH = NODE_MAX_DEPTH
"""The deepest element nesting accepted (BT.CPP 4.9+ has the same limit)."""


class XmlError(TreeDefinitionError):
    """An XML document is malformed, or uses a feature aiobt refuses (DTDs, entities)."""


class _Origin:
    """What the elements of one parse share: the file name, and the text, from which
    the start line of every element is found on demand (and then kept)."""

    __slots__ = ("_lines", "_text", "source")

    def __init__(self, text: str | bytes, source: str, lines: list[int] | None = None) -> None:
        self.source = source
        self._text = text
        self._lines = lines  # the start line of each element, in document order

    def line(self, index: int) -> int:
        lines = self._lines
        if lines is None:  # the fast parser's: the safe one gives the lines
            lines = self._lines = _parse_safe(self._text, self.source)._origin._lines
            assert lines is not None
        return lines[index]


class Element(ET.Element):
    """One XML element: an :class:`xml.etree.ElementTree.Element` (``tag``, ``attrib`` in
    document order, ``len(element)``, ``element[i]`` and iteration over the children)
    that knows its file (:attr:`source`) and line (:attr:`line`)."""

    __slots__ = ("_index", "_origin")
    _origin: _Origin
    _index: int  # the element's position in its document, in document order

    if TYPE_CHECKING:  # the children (and descendants) are Elements too

        def __iter__(self) -> Iterator[Element]: ...
        def iter(self, tag: str | None = None) -> Generator[Element]: ...
        @overload  # type: ignore[override]
        def __getitem__(self, index: SupportsIndex, /) -> Element: ...
        @overload
        def __getitem__(self, index: slice, /) -> list[Element]: ...
        def __getitem__(self, index: SupportsIndex | slice, /) -> Element | list[Element]: ...

    @property
    def attributes(self) -> dict[str, str]:
        """The attributes, in document order (``attrib``)."""
        return self.attrib

    @property
    def children(self) -> list[Element]:
        """A new list of the child elements."""
        return list(self)

    @property
    def source(self) -> str:
        """The file name, or ``"<string>"``."""
        return self._origin.source

    @property
    def line(self) -> int:
        """The line the element's start tag is on."""
        return self._origin.line(self._index)

    def where(self) -> str:
        """``"file.xml, line 12"``."""
        return f"{self.source}, line {self.line}"

    def __repr__(self) -> str:
        return f"Element({self.tag!r}, {self.attrib!r}, {self.where()!r})"


class _Refused(Exception):
    def __init__(self, message: str, line: int) -> None:
        super().__init__(message)
        self.line = line


# What only the safe parser handles: a DTD, and namespaces (the fast one resolves them).
_SAFE_ONLY = ("<!DOCTYPE", "<!ENTITY", "xmlns", "xml:")


def parse_xml(text: str | bytes, source: str = "<string>") -> Element:
    """Parse *text* and return its root element.

    Raises:
        XmlError: the text is not well-formed XML, has a DTD or entity declarations,
            or nests elements deeper than :data:`MAX_DEPTH`.
    """
    if isinstance(text, str) and not any(marker in text for marker in _SAFE_ONLY):
        root = _parse_fast(text, source)
        if root is not None:
            return root
    return _parse_safe(text, source)


_all_children = itemgetter(slice(None))


def _parse_fast(text: str, source: str) -> Element | None:
    """The root element, by the C parser; None if the safe parser must decide (the
    text is malformed, or nests too deeply)."""
    parser = ET.XMLParser(target=ET.TreeBuilder(element_factory=Element))
    try:
        parser.feed(text)
        root = cast(Element, parser.close())
    except (SyntaxError, ValueError):  # ET.ParseError; bad Unicode
        return None
    # Breadth first, level by level, in C: the number of levels is the nesting depth.
    level: list[Element] = [root]
    for _ in range(MAX_DEPTH):
        level = list(chain.from_iterable(map(_all_children, filter(len, level))))
        if not level:
            break
    else:
        return None
    origin = _Origin(text, source)
    for index, element in enumerate(root.iter()):
        element._origin = origin
        element._index = index
    return root


def _parse_safe(text: str | bytes, source: str) -> Element:
    """The root element, by expat with handlers that refuse DTDs and entities."""
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    lines: list[int] = []
    origin = _Origin(text, source, lines)
    roots: list[Element] = []
    # The open elements, innermost last, under a list that receives the document's.
    stack: list[Element | list[Element]] = [roots]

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
        element = Element(tag, attributes)
        element._origin = origin
        element._index = len(lines)
        lines.append(parser.CurrentLineNumber)
        stack[-1].append(element)
        stack.append(element)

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
