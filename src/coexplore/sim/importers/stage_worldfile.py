"""Stage worldfile syntax (``.world`` / ``.inc``) -> a tree of entities, as Stage's own
``Worldfile`` reads it (libstage/worldfile.cc), without any model semantics:

- ``# comment`` to the end of the line; strings in double quotes; numbers; words (which may end
  in an index, ``point[3]``); ``( )`` around an entity's body, ``[ ]`` around a tuple;
- ``include "file"`` inserts the tokens of another file (a relative name is relative to the
  directory of the main world file, also in nested includes, as in Stage);
- ``define NAME PARENT ( body )`` defines a macro: an entity ``NAME ( items )`` is the entity
  ``PARENT ( body )`` (recursively) with ``items`` applied after the body, so they override it;
  a macro is known from its definition on, as in Stage;
- ``TYPE ( items )`` is an entity; an item is a property ``name value`` / ``name [ v ... ]`` or a
  nested entity; a later property of the same name wins.
"""
from __future__ import annotations

import errno

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple, Union

from coexplore.sim.world import WorldError

__all__ = ["Entity", "Property", "parse_worldfile", "MAX_WORLDFILE_BYTES"]

MAX_WORLDFILE_BYTES = 4 * 1024 * 1024
MAX_INCLUDE_DEPTH = 16
MAX_TOKENS = 2_000_000
MAX_MACRO_DEPTH = 32
MAX_ENTITIES = 200_000

Value = Union[float, str, List[Union[float, str]]]

_TOKEN = re.compile(r"""
    (?P<skip>(?:[ \t\r\f\v\n]+|\#[^\n]*)+)
  | (?P<string>"[^"\n]*")
  | (?P<number>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?![A-Za-z_]))
  | (?P<word>[A-Za-z_][A-Za-z0-9_.\-]*(?:\[\d+\])?)
  | (?P<open>\()
  | (?P<close>\))
  | (?P<tuple_open>\[)
  | (?P<tuple_close>\])
  | (?P<bad>.)
""", re.VERBOSE | re.DOTALL)


@dataclass
class Token:
    kind: str
    text: str
    file: Path
    line: int

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass
class Property:
    """A property's value (a number, a string or a tuple of them) and the token naming it."""
    value: Value
    token: Token

    @property
    def where(self) -> str:
        return self.token.where


@dataclass
class Entity:
    """An entity: ``type`` as written, ``base`` the built-in type its macros end in, the macro
    chain (outermost first), properties and nested entities in file order."""
    type: str
    base: str
    macros: List[str]
    token: Token
    props: Dict[str, Property] = field(default_factory=dict)
    children: List["Entity"] = field(default_factory=list)

    @property
    def where(self) -> str:
        return self.token.where

    def get(self, name: str, default=None):
        prop = self.props.get(name)
        return default if prop is None else prop.value

    def label(self) -> str:
        name = self.get("name")
        return f"{self.type} {name!r}" if isinstance(name, str) else self.type


def _read(path: Path, where: str) -> str:
    try:
        from coexplore.paths import read_bytes
        # A regular file only: an include of /dev/zero or a FIFO hung here.
        data = read_bytes(path, limit=MAX_WORLDFILE_BYTES)
        return data.decode("utf-8", errors="replace")
    except OSError as exc:
        if exc.errno == errno.EFBIG:
            raise WorldError(f"{where}: {path} is more than the limit of "
                             f"{MAX_WORLDFILE_BYTES} bytes for a worldfile") from None
        raise WorldError(f"{where}: cannot read {path}: {exc.strerror or exc}") from None


def tokenize(path: Path, files: List[Path], depth: int = 0, where: Optional[str] = None,
             base: Optional[Path] = None) -> List[Token]:
    """Tokens of ``path`` with every ``include`` expanded; ``files`` collects each file read.
    Relative includes, nested ones too, are resolved against ``base``: the directory of the
    main world file, as Stage does."""
    base = path.parent if base is None else base
    if depth > MAX_INCLUDE_DEPTH:
        raise WorldError(f"{where}: includes nested more than {MAX_INCLUDE_DEPTH} deep "
                         "(an include cycle?)")
    text = _read(path, where or str(path))
    files.append(path)
    tokens: List[Token] = []
    line = 1
    pending_include: Optional[Token] = None
    for match in _TOKEN.finditer(text):
        kind, value = match.lastgroup, match.group()
        if kind == "skip":
            line += value.count("\n")
            continue
        if kind == "bad":
            raise WorldError(f"{path}:{line}: syntax error: unexpected character {value!r}")
        token = Token(kind, value, path, line)
        if pending_include is not None:
            if kind != "string":
                raise WorldError(f"{token.where}: syntax error in include statement: expected "
                                 f"a quoted file name, got {value!r}")
            target = Path(value[1:-1]).expanduser()
            if not target.is_absolute():
                target = base / target
            tokens.extend(tokenize(target, files, depth + 1, token.where, base))
            pending_include = None
        elif kind == "word" and value == "include":
            pending_include = token
        else:
            tokens.append(token)
        if len(tokens) > MAX_TOKENS:
            raise WorldError(f"{path}: more than {MAX_TOKENS} tokens")
    if pending_include is not None:
        raise WorldError(f"{pending_include.where}: incomplete include statement")
    return tokens


class _Parser:
    def __init__(self, tokens: List[Token], path: Path) -> None:
        self.tokens, self.path, self.i = tokens, path, 0
        self.macros: Dict[str, Tuple[str, List[Token]]] = {}
        self.count = 0

    def peek(self, offset: int = 0) -> Optional[Token]:
        j = self.i + offset
        return self.tokens[j] if j < len(self.tokens) else None

    def fail(self, token: Optional[Token], message: str) -> WorldError:
        where = token.where if token is not None else f"{self.path}: end of file"
        return WorldError(f"{where}: {message}")

    def body(self, start: Token) -> List[Token]:
        """Tokens between the ``(`` at the cursor and its matching ``)``; cursor after it."""
        opening = self.peek()
        if opening is None or opening.kind != "open":
            raise self.fail(opening or start, f"expected '(' after {start.text!r}")
        depth, j = 0, self.i
        while j < len(self.tokens):
            kind = self.tokens[j].kind
            depth += kind == "open"
            depth -= kind == "close"
            if depth == 0:
                body = self.tokens[self.i + 1:j]
                self.i = j + 1
                return body
            j += 1
        raise self.fail(opening, f"missing ')' for {start.text!r} opened here")

    def value(self, name: Token) -> Value:
        token = self.peek()
        if token is None:
            raise self.fail(name, f"property {name.text!r} has no value")
        if token.kind == "number":
            self.i += 1
            return float(token.text)
        if token.kind == "string":
            self.i += 1
            return token.text[1:-1]
        if token.kind == "tuple_open":
            self.i += 1
            values: List[Union[float, str]] = []
            while True:
                item = self.peek()
                if item is None:
                    raise self.fail(token, f"missing ']' in property {name.text!r}")
                self.i += 1
                if item.kind == "tuple_close":
                    return values
                if item.kind == "number":
                    values.append(float(item.text))
                elif item.kind == "string":
                    values.append(item.text[1:-1])
                else:
                    raise self.fail(item, f"property {name.text!r}: expected numbers or strings "
                                          f"in [ ], got {item.text!r}")
        raise self.fail(token, f"property {name.text!r}: expected a number, a quoted string "
                               f"or [ ... ], got {token.text!r}")

    def items(self, tokens: List[Token], entity: Optional[Entity], top: List[Entity],
              depth: int, top_props: Dict[str, Property]) -> None:
        """Parse ``tokens`` (a body, or the whole file when ``entity`` is None) into ``entity``."""
        saved, self.tokens, self.i = (self.tokens, self.i), tokens, 0
        try:
            while self.i < len(self.tokens):
                token = self.tokens[self.i]
                if token.kind != "word":
                    raise self.fail(token, f"syntax error: expected a property or entity name, "
                                           f"got {token.text!r}")
                self.i += 1
                if token.text == "define" and entity is None:
                    self.define(token)
                    continue
                nxt = self.peek()
                if nxt is not None and nxt.kind == "open":
                    body = self.body(token)
                    child = self.entity(token, body, depth)
                    (entity.children if entity is not None else top).append(child)
                else:
                    prop = Property(self.value(token), token)
                    (entity.props if entity is not None else top_props)[token.text] = prop
        finally:
            self.tokens, self.i = saved

    def define(self, keyword: Token) -> None:
        name, parent = self.peek(), self.peek(1)
        if name is None or parent is None or name.kind != "word" or parent.kind != "word":
            raise self.fail(name or keyword, "macro definition: expected "
                                             "'define NAME PARENT ( ... )'")
        self.i += 2
        self.macros[name.text] = (parent.text, self.body(name))

    def entity(self, head: Token, items: List[Token], depth: int) -> Entity:
        if depth > MAX_MACRO_DEPTH:
            raise self.fail(head, f"macros nested more than {MAX_MACRO_DEPTH} deep "
                                  f"(a define cycle through {head.text!r}?)")
        self.count += 1
        if self.count > MAX_ENTITIES:
            raise self.fail(head, f"more than {MAX_ENTITIES} entities")
        macro = self.macros.get(head.text)
        if macro is not None:
            parent, body = macro
            base_head = Token("word", parent, head.file, head.line)
            entity = self.entity(base_head, body, depth + 1)
            entity.type = head.text
            entity.macros.insert(0, head.text)
            entity.token = head
        else:
            entity = Entity(type=head.text, base=head.text, macros=[], token=head)
        self.items(items, entity, [], depth + 1, {})
        return entity


def parse_worldfile(path: Path) -> Tuple[Dict[str, Property], List[Entity], List[Path]]:
    """``(world properties, top-level entities, files read)`` of a worldfile."""
    files: List[Path] = []
    tokens = tokenize(Path(path), files)
    parser = _Parser(tokens, Path(path))
    top: List[Entity] = []
    props: Dict[str, Property] = {}
    parser.items(tokens, None, top, 0, props)
    return props, top, files
