"""A YAML loader with limits, for every file and inline text a user hands us (issue 11, item 3).

``yaml.safe_load`` builds whatever the text describes: a 50-byte "billion laughs" alias bomb
becomes a structure of 10**9 references that any later walk over it (JSON for a run key, a check
of every entry) expands for hours; ``&a [*a]`` is a list that contains itself; and 100 000 nested
brackets end in a ``RecursionError`` traceback from PyYAML's recursive composer. This loader
checks, **before anything is constructed**:

- the size of the text (``MAX_BYTES``) and that a file is UTF-8;
- the nesting depth (``MAX_DEPTH``), counted while composing, so the recursion never gets deep;
- the number of aliases (``MAX_ALIASES``), and that no alias refers to a node that contains it
  (recursive structures);
- the number of nodes once every alias is expanded (``MAX_NODES``), computed on the composed node
  graph without expanding it.

Any violation raises :class:`YAMLLimitError`, a ``yaml.YAMLError`` (so existing handlers of
invalid YAML catch it) and a ``ValueError``; the message says which limit and where.
"""
from __future__ import annotations

import errno
import os
from pathlib import Path
from typing import Any, Dict, List, Union

import yaml

__all__ = ["YAMLLimitError", "load", "read_text", "load_file", "MAX_BYTES", "MAX_DEPTH",
           "MAX_ALIASES", "MAX_NODES"]

MAX_BYTES = 4 * 1024 * 1024      #: text size; a sweep listing 100 000 seeds is ~0.7 MB
MAX_DEPTH = 64                   #: nested collections; our files use at most 4
MAX_ALIASES = 1000               #: ``*alias`` uses
MAX_NODES = 2_000_000            #: nodes after expanding every alias


class YAMLLimitError(yaml.YAMLError, ValueError):
    """YAML text that exceeds a limit of this loader (size, depth, aliases, expanded size) or is
    not UTF-8. The message names the limit and, where known, the line."""


def _where(mark) -> str:
    return f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""


class _LimitedLoader(yaml.SafeLoader):
    """SafeLoader whose composer counts depth and aliases and rejects recursive aliases."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0
        self._open_anchors: List[str] = []

    def compose_node(self, parent, index):  # noqa: D401 - PyYAML API
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise YAMLLimitError(f"more than {MAX_ALIASES} aliases{_where(event.start_mark)}")
            if event.anchor in self._open_anchors:
                raise YAMLLimitError(f"alias *{event.anchor} refers to a node that contains it "
                                     f"(a recursive structure){_where(event.start_mark)}")
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise YAMLLimitError(f"nested deeper than {MAX_DEPTH} levels"
                                 f"{_where(event.start_mark)}")
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            self._open_anchors.append(anchor)
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1
            if anchor is not None:
                self._open_anchors.pop()


def _expanded_size(root: yaml.Node) -> int:
    """Nodes of ``root`` with every alias expanded, on the (acyclic) node graph; stops early."""
    sizes: Dict[int, int] = {}
    stack = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if key in sizes:
            continue
        children: List[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if not children_done:
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)
            continue
        total = 1 + sum(sizes[id(c)] for c in children)
        if total > MAX_NODES:
            raise YAMLLimitError(f"more than {MAX_NODES} nodes once its aliases are expanded "
                                 f"(an alias bomb?){_where(node.start_mark)}")
        sizes[key] = total
    return sizes[id(root)]


def load(text: Union[str, bytes]) -> Any:
    """Parse one YAML document within the limits (see the module docstring); ``None`` for an
    empty document. Raises ``yaml.YAMLError`` (:class:`YAMLLimitError` for a limit)."""
    if isinstance(text, bytes):
        text = _decode(text)
    if len(text) > MAX_BYTES:
        raise YAMLLimitError(f"larger than {MAX_BYTES // (1024 * 1024)} MB")
    loader = _LimitedLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _expanded_size(node)
        return loader.construct_document(node)
    except YAMLLimitError:
        raise
    except yaml.MarkedYAMLError as exc:
        # PyYAML's messages span several lines (with a caret drawing); errors here are one line.
        raise yaml.YAMLError(_one_line(exc)) from None
    finally:
        loader.dispose()


def _one_line(exc: yaml.MarkedYAMLError) -> str:
    parts = [p for p in (exc.context, exc.problem) if p]
    mark = exc.problem_mark or exc.context_mark
    return " ".join(parts or [type(exc).__name__]) + _where(mark)


def _decode(data: bytes) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise YAMLLimitError(f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                             f"{exc.start})") from None


def read_text(path: Union[str, os.PathLike]) -> str:
    """The UTF-8 text of ``path``, at most ``MAX_BYTES`` read. OSError for I/O errors,
    :class:`YAMLLimitError` for a larger or non-UTF-8 file."""
    from coexplore.paths import read_bytes
    try:
        data = read_bytes(path, limit=MAX_BYTES)   # a regular file only: a FIFO does not hang
    except OSError as exc:
        if exc.errno == errno.EFBIG:
            raise YAMLLimitError(f"larger than {MAX_BYTES // (1024 * 1024)} MB") from None
        raise
    return _decode(data)


def load_file(path: Union[str, os.PathLike]) -> Any:
    """:func:`load` of :func:`read_text`; OSError for I/O errors, ``yaml.YAMLError`` otherwise."""
    return load(read_text(Path(path)))
