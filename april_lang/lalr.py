"""The engine of the parser: a lexer and an LALR(1) shift-reduce automaton run from the tables of
grammar/tables.py, which lark computes from grammar/modula2.lark (april_lang/lark_tables.py).

It is lark's LALR parser with its basic lexer, cut to what APRIL uses, so that a process start
needs neither lark nor its grammar compiler: the tables are a Python module, loaded from its cached
bytecode. It behaves as lark 1.x does with ``maybe_placeholders=True`` and ``on_error``, token for
token and error for error: the same terminals in the same order, reserved words re-typed from
identifiers, placeholders (None) for missing ``[optional]`` parts, ``_rules`` spliced into their
parent, ``?rules`` of one child replaced by it, and the same resumption after an error.

    Parser(tables, builder).parse(text, start, on_error) -> the value of the start symbol

``builder`` has a method per rule (the rule's alias or name), which gets the rule's children
and returns its value. ``on_error(error)`` gets each UnexpectedCharacters or UnexpectedToken; it
may repair the parse through ``error.parser`` (the automaton's state and the lexer's, see
ParserState and LexerState), and returns True to resume or False to stop (the error is raised).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from operator import itemgetter

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any


class Token(str):
    """A token: its text (the str), its terminal (``type``) and where it is in the input."""

    type: str
    start_pos: int
    line: int
    column: int
    end_pos: int  # (lark's end_line and end_column are not kept: nothing reads them)

    def __new__(
        cls,
        kind: str,
        value: str,
        start_pos: int = 0,
        line: int = 1,
        column: int = 1,
        end_pos: int = 0,
    ) -> Token:
        token = super().__new__(cls, value)
        token.type = kind
        token.start_pos, token.line, token.column = start_pos, line, column
        token.end_pos = end_pos
        return token

    @classmethod
    def new_borrow_pos(cls, kind: str, value: str, borrow: Token) -> Token:
        """A token of another kind and text at the place of ``borrow``."""
        b = borrow
        return cls(kind, value, b.start_pos, b.line, b.column, b.end_pos)

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {str(self)!r})"


# ---------------------------------------------------------------- errors


class UnexpectedInput(Exception):
    """A syntax error; ``parser`` is the parse stopped there (set when the automaton ran)."""

    parser: Resumable | None = None


class UnexpectedCharacters(UnexpectedInput):
    """No terminal matches the input at pos_in_stream."""

    def __init__(self, text: str, pos: int, line: int, column: int):
        super().__init__(f"no terminal matches {text[pos]!r} at line {line} col {column}")
        self.pos_in_stream, self.line, self.column = pos, line, column
        self.char = text[pos]


class UnexpectedToken(UnexpectedInput):
    """The automaton has no move for the token; ``expected``: the terminals it has moves for."""

    def __init__(self, token: Token, expected: set[str]):
        super().__init__(f"unexpected token {token!r}, expected one of {sorted(expected)}")
        self.token, self.expected = token, expected
        self.pos_in_stream, self.line, self.column = token.start_pos, token.line, token.column


# ---------------------------------------------------------------- the lexer


class LexerState:
    """Where the lexer is in the text (a copy lexes ahead without moving the original)."""

    def __init__(self, text: str, pos: int = 0, line: int = 1, line_start: int = 0):
        self.text, self.pos, self.line, self.line_start = text, pos, line, line_start
        self.last_token: Token | None = None

    def __copy__(self) -> LexerState:
        state = LexerState(self.text, self.pos, self.line, self.line_start)
        state.last_token = self.last_token
        return state

    @property
    def column(self) -> int:
        return self.pos - self.line_start + 1

    def advance(self, value: str, newlines: bool = True) -> None:
        """Move past value (the text at pos)."""
        if newlines:
            count = value.count("\n")
            if count:
                self.line += count
                self.line_start = self.pos + value.rindex("\n") + 1
        self.pos += len(value)


class Lexer:
    """lark's basic lexer: at each place the first terminal of the list that matches, reserved
    words re-typed (an identifier spelt as one), ignored terminals (blanks) skipped."""

    def __init__(self, tables: Any):
        pattern = "|".join(f"(?P<{name}>{regexp})" for name, regexp in tables.TOKENS)
        self.scanner = re.compile(pattern)
        self.retype: dict[str, dict[str, str]] = tables.RETYPE
        self.ignore: frozenset[str] = tables.IGNORE
        self.newlines: frozenset[str] = tables.NEWLINES

    def lex(self, state: LexerState) -> Iterator[Token]:
        while (token := self.next_token(state)) is not None:
            yield token

    def next_token(self, state: LexerState) -> Token | None:
        text = state.text
        while state.pos < len(text):
            found = self.scanner.match(text, state.pos)
            if found is None:
                raise UnexpectedCharacters(text, state.pos, state.line, state.column)
            value, kind = found.group(), found.lastgroup
            assert kind is not None
            start, line, column = state.pos, state.line, state.column
            state.advance(value, kind in self.newlines)
            if kind in self.ignore:
                continue
            retyped = self.retype.get(kind)
            if retyped is not None:
                kind = retyped.get(value, kind)
            token = Token(kind, value, start, line, column, state.pos)
            state.last_token = token
            return token
        return None


class LexerThread:
    """A lexer and its place in one text."""

    def __init__(self, lexer: Lexer, state: LexerState):
        self.lexer, self.state = lexer, state

    def lex(self) -> Iterator[Token]:
        return self.lexer.lex(self.state)

    def __copy__(self) -> LexerThread:
        return LexerThread(self.lexer, self.state.__copy__())


# ---------------------------------------------------------------- the automaton


class Rule:
    """A production as the automaton reduces it: ``origin`` (its nonterminal), ``size`` (symbols
    popped) and ``build`` (children -> value)."""

    def __init__(self, origin: str, size: int, build: Callable[[list], Any]):
        self.origin, self.size, self.build = origin, size, build


class ParseTable:
    """ACTIONS[state][symbol]: n >= 0 shifts (or, on a nonterminal, goes) to state n; n < 0
    reduces by rule -n - 1. START and END: the first and the accepting state of each start symbol."""

    def __init__(self, tables: Any, rules: list[Rule]):
        self.actions: list[dict[str, int]] = tables.ACTIONS
        self.rules = rules
        self.start_states: dict[str, int] = tables.START
        self.end_states: dict[str, int] = tables.END
        # What Parser.parse_from_state reduces by: (size, origin, build) of each rule, build None
        # for a ?rule of one child (the value stays, only the state changes).
        self.steps: list[tuple[int, str, Callable[[list], Any] | None]] = []


class ParserState:
    """The automaton's stacks: states, and the values of the symbols parsed."""

    def __init__(self, table: ParseTable, start: str):
        self.table = table
        self.end_state = table.end_states[start]
        self.state_stack = [table.start_states[start]]
        self.value_stack: list[Any] = []

    def feed_token(self, token: Token, is_end: bool = False) -> Any:
        """Shift the token, after the reductions it calls for; at the end, the start symbol's value."""
        states, values = self.state_stack, self.value_stack
        actions, rules = self.table.actions, self.table.rules
        while True:
            row = actions[states[-1]]
            action = row.get(token.type)
            if action is None:
                raise UnexpectedToken(token, {s for s in row if s.isupper()})
            if action >= 0:
                states.append(action)
                values.append(token)
                return None
            rule = rules[-action - 1]
            if rule.size:
                children = values[-rule.size :]
                del states[-rule.size :]
                del values[-rule.size :]
            else:
                children = []
            value = rule.build(children)
            states.append(actions[states[-1]][rule.origin])
            values.append(value)
            if is_end and states[-1] == self.end_state:
                return value


class Resumable:
    """A parse stopped at an error: its automaton and lexer, to repair and resume."""

    def __init__(self, parser: Parser, parser_state: ParserState, lexer_thread: LexerThread):
        self.parser, self.parser_state, self.lexer_thread = parser, parser_state, lexer_thread

    def feed_token(self, token: Token) -> Any:
        return self.parser_state.feed_token(token, token.type == "$END")

    def resume_parse(self) -> Any:
        return self.parser.parse_from_state(
            self.parser_state, self.lexer_thread, self.lexer_thread.state.last_token
        )


class Parser:
    def __init__(self, tables: Any, builder: Any):
        self.lexer = Lexer(tables)
        self.table = ParseTable(tables, [Rule(r[0], r[1], rule_builder(r, builder)) for r in tables.RULES])
        self.table.steps = [(r[1], r[0], step_builder(r, builder)) for r in tables.RULES]

    def parse(self, text: str, start: str, on_error: Callable[[UnexpectedInput], bool] | None = None) -> Any:
        thread = LexerThread(self.lexer, LexerState(text))
        try:
            return self.parse_from_state(ParserState(self.table, start), thread)
        except UnexpectedInput as error:
            if on_error is None:
                raise
            return self.recover(error, on_error)

    def recover(self, error: UnexpectedInput, on_error: Callable[[UnexpectedInput], bool]) -> Any:
        """Hand each error to on_error and resume, as lark does: after an illegal character the
        lexer skips it unless on_error moved it; the same end of input twice stops."""
        while True:
            assert error.parser is not None
            lexer_state = error.parser.lexer_thread.state
            pos = lexer_state.pos
            if not on_error(error):
                raise error
            if isinstance(error, UnexpectedCharacters) and pos == lexer_state.pos:
                lexer_state.advance(lexer_state.text[pos : pos + 1])
            try:
                return error.parser.resume_parse()
            except UnexpectedToken as again:
                assert again.parser is not None
                if (
                    isinstance(error, UnexpectedToken)
                    and error.token.type == again.token.type == "$END"
                    and error.parser.parser_state is again.parser.parser_state
                ):
                    raise again from None
                error = again
            except UnexpectedCharacters as again:
                error = again

    def parse_from_state(
        self, state: ParserState, thread: LexerThread, last_token: Token | None = None
    ) -> Any:
        """Lex and parse to the end of the input (the start symbol's value), or raise the error.

        The lexer of Lexer.next_token and the automaton of ParserState.feed_token, in one loop
        with their state in local variables (a large program spends its parse here: a call per
        token and per reduction, and an attribute per variable, cost a third of the time). On an
        error the lexer's state is written back first, as next_token leaves it, so that the
        repair (parser.py) and resumption find everything where the two methods would have.
        """
        lexer, lexing = self.lexer, thread.state
        text, pos, line, line_start = lexing.text, lexing.pos, lexing.line, lexing.line_start
        size = len(text)
        match, ignore, newlines = lexer.scanner.match, lexer.ignore, lexer.newlines
        retype = lexer.retype
        states, values = state.state_stack, state.value_stack
        actions = self.table.actions
        reductions = self.table.steps[::-1]  # reductions[action] (action < 0) is the rule's step
        new_token = str.__new__
        token = last_token
        top = states[-1] if states else 0  # states[-1], kept in a local
        try:
            while pos < size:
                found = match(text, pos)
                if found is None:
                    raise UnexpectedCharacters(text, pos, line, pos - line_start + 1)
                kind = found.lastgroup
                assert kind is not None  # every alternative of the scanner is a named group
                start, pos = pos, found.end()
                if kind in ignore:
                    if kind in newlines:
                        count = text.count("\n", start, pos)
                        if count:
                            line += count
                            line_start = text.rindex("\n", start, pos) + 1
                    continue
                token_line, column = line, start - line_start + 1
                if kind in newlines:
                    count = text.count("\n", start, pos)
                    if count:
                        line += count
                        line_start = text.rindex("\n", start, pos) + 1
                value = text[start:pos]
                retyped = retype.get(kind)
                if retyped is not None:
                    kind = retyped.get(value, kind)
                token = new_token(Token, value)
                token.type, token.start_pos, token.end_pos = kind, start, pos
                token.line, token.column = token_line, column
                while True:  # the automaton: reductions, then the shift of the token
                    action = actions[top].get(kind)
                    if action is None:
                        raise UnexpectedToken(token, {s for s in actions[top] if s.isupper()})
                    if action >= 0:
                        states.append(action)
                        values.append(token)
                        top = action
                        break
                    popped, origin, build = reductions[action]
                    if build is None:  # a ?rule of one child: the child is the value
                        top = states[-1] = actions[states[-2]][origin]
                        continue
                    if popped:
                        children = values[-popped:]
                        del states[-popped:]
                        del values[-popped:]
                    else:
                        children = []
                    values.append(build(children))
                    top = actions[states[-1]][origin]
                    states.append(top)
        except UnexpectedInput as error:
            lexing.pos, lexing.line, lexing.line_start, lexing.last_token = pos, line, line_start, token
            error.parser = Resumable(self, state, thread)
            raise
        lexing.pos, lexing.line, lexing.line_start, lexing.last_token = pos, line, line_start, token
        try:
            end = Token.new_borrow_pos("$END", "", token) if token else Token("$END", "", 0, 1, 1)
            return state.feed_token(end, True)
        except UnexpectedInput as error:
            error.parser = Resumable(self, state, thread)
            raise


def rule_builder(rule: tuple, builder: Any) -> Callable[[list], Any]:
    """children -> value for one rule of RULES: (origin, size, name, expand1, include, nones).

    include lists the children kept, as (index, spliced, placeholders before it): anonymous
    tokens are dropped, a ``_rule``'s children spliced in, None put where an [optional] part is
    missing (and ``nones`` more at the end); then a ``?rule`` of one child gives that child, a
    ``_rule`` its children (a list, spliced by its parent), any other the builder's method.
    """
    _origin, _size, name, expand1, include, nones = rule
    method = getattr(builder, name, None) if name is not None else None

    def build(children: list) -> Any:
        if include is None:
            kept = children
        else:
            kept = []
            for index, spliced, placeholders in include:
                if placeholders:
                    kept += [None] * placeholders
                if spliced:
                    kept += children[index]
                else:
                    kept.append(children[index])
            if nones:
                kept += [None] * nones
        if expand1 and len(kept) == 1:
            return kept[0]
        if method is None:
            return kept  # a _rule: its parent splices it
        return method(*kept)

    return build


def step_builder(rule: tuple, builder: Any) -> Callable[[list], Any] | None:
    """rule_builder's build with its choices made once, for the parse loop: None for a ?rule of
    one child (the child is the value); for a rule that splices a _rule, rule_builder's build.

    Without splices the kept children are fixed: `picks` indexes them, a placeholder picks the
    None appended after the children (index size).
    """
    _origin, size, name, expand1, include, nones = rule
    if size == 1 and expand1 and not nones and include in (None, ((0, False, 0),)):
        return None
    if include is not None and any(spliced for _index, spliced, _placeholders in include):
        return _splicing(rule, builder)
    method = getattr(builder, name, None) if name is not None else None
    if include is None:
        picks = list(range(size))
    else:
        picks = []
        for index, _spliced, placeholders in include:
            picks += [size] * placeholders + [index]
    picks += [size] * nones
    padded = size in picks
    if expand1 and len(picks) == 1:
        return _picked_one(picks[0], padded)
    if method is None:
        return _picked_list(picks, padded)
    return _called(method, picks, padded, size)


def _splicing(rule: tuple, builder: Any) -> Callable[[list], Any]:
    """rule_builder's build for a rule that splices a _rule's children, the first of them kept
    in the list the _rule made rather than copied: a repetition, `_x: _x ";" item`, builds its
    list by one append per item (a copy per item would be quadratic: a module body of 10,000
    statements). That list is the _rule's own, made by its reduction, which only this
    reduction reads."""
    include = rule[4]
    first, spliced, placeholders = include[0]
    if not spliced or placeholders:
        return rule_builder(rule, builder)
    rest = include[1:]

    def build(children: list) -> Any:
        kept = children[first]
        for index, splice, before in rest:
            if before:
                kept += [None] * before
            if splice:
                kept += children[index]
            else:
                kept.append(children[index])
        return finish(kept)

    finish = _finisher(rule, builder)
    return build


def _finisher(rule: tuple, builder: Any) -> Callable[[list], Any]:
    """The end of rule_builder's build: the nones added, then the ?rule's one child, the
    _rule's list or the builder's method."""
    _origin, _size, name, expand1, _include, nones = rule
    method = getattr(builder, name, None) if name is not None else None

    def finish(kept: list) -> Any:
        if nones:
            kept += [None] * nones
        if expand1 and len(kept) == 1:
            return kept[0]
        if method is None:
            return kept
        return method(*kept)

    return finish


def _picked_one(pick: int, padded: bool) -> Callable[[list], Any]:
    if padded:
        return lambda children: None
    return lambda children: children[pick]


def _picked_list(picks: list[int], padded: bool) -> Callable[[list], Any]:
    def build(children: list) -> list:
        if padded:
            children.append(None)
        return [children[i] for i in picks]

    return build


def _called(method: Callable, picks: list[int], padded: bool, size: int) -> Callable[[list], Any]:
    if picks == list(range(size)):
        return lambda children: method(*children)
    if len(picks) <= 1:
        return lambda children: method(*[None if i == size else children[i] for i in picks])
    get = itemgetter(*picks)

    def build(children: list) -> Any:
        if padded:
            children.append(None)
        return method(*get(children))

    return build
