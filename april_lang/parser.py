"""The front end: APRIL (PIM Modula-2) source text -> AST (april_lang/ast.py).

    parse_module(source, filename)      a program module (.april, .mod)
    parse_definition(source, filename)  a definition module
    parse_repl(source)                  the items of one interactive input

Each returns the AST (april_lang/ast.py) or raises CompileErrors, whatever the
input.  (filename is accepted for symmetry with the other passes; diagnostics
carry positions only, the caller names the file when it prints them.)

Comments are blanked by the pre-pass of comments.py; one LALR(1) parser over
grammar/modula2.lark then lexes and parses, and builds the AST while it parses:
the methods of _Builder are its reduction callbacks, so no parse tree is made.
Its tables are lark's (made by lark_tables.py into grammar/tables.py, a Python module
loaded from its cached bytecode) and its engine is lalr.py, lark's LALR parser cut to
what is used here: a process start needs neither lark nor its grammar compiler.

Every failure is a CompileErrors (errors.py).  A syntax error is described the
way a compiler would ("missing ';'"), then the parser repairs the parse -- by
inserting the missing token, dropping the last symbols parsed, or skipping or
replacing the token -- but only with a repair after which the next tokens of the
input parse; if none does, it stops.  Errors on the line of the last one, or a
token or two after it, are not reported.  So no cascade follows the first error.
"""

from __future__ import annotations

import functools
import os
import re
from itertools import islice

from april_lang import ast
from april_lang.comments import Cleaned, LineIndex, blank_comments
from april_lang.errors import CompileErrors, Diagnostic
from april_lang.gc_pause import collector_paused
from april_lang.lalr import Parser, ParserState, Token, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from april_lang.record import record

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    from typing import Any

Item = ast.Import | ast.Decl | ast.Stmt


def parse_module(source: str, filename: str = "<input>") -> ast.Module:
    """Parse a program (or implementation) module."""
    return _parse(source, "module")


def parse_definition(source: str, filename: str = "<interface>") -> ast.DefinitionModule:
    """Parse a definition module (also the interface text of a native module)."""
    return _parse(source, "definition")


def parse_repl(source: str) -> list[Item]:
    """Parse one input of an interactive session: imports, declarations, statements.

    When the input is merely unfinished (an open IF, PROCEDURE, comment or string),
    the CompileErrors raised has ``incomplete`` set: the REPL should read more lines.
    """
    return _parse(source, "repl")


# ---------------------------------------------------------------- the parser


@functools.cache
def _parser() -> Parser:
    return Parser(_tables(), _Builder())


@functools.cache
def _tables() -> Any:
    """grammar/tables.py, if it was made from the grammar as it is; else tables made now, by lark."""
    from april_lang.grammar import tables

    with open(os.path.join(os.path.dirname(__file__), "grammar", "modula2.lark"), encoding="utf-8") as f:
        grammar = f.read()
    if tables.GRAMMAR == grammar:
        return tables
    from april_lang.lark_tables import build  # the grammar changed: remake grammar/tables.py

    return build(grammar)


@collector_paused
def _parse(source: str, start: str) -> Any:
    """Scan, parse from the start symbol, check END names and nesting; raise on any error."""
    cleaned = blank_comments(source, cut_illegal=True)
    errors = _SyntaxErrors(cleaned.text)
    result = None
    try:
        result = _parser().parse(cleaned.text, start, errors.recover)
    except UnexpectedInput as failure:
        errors.stop(failure)
    except _NodeError as failure:
        errors.add(failure.pos, failure.message)
    diagnostics = _lexical_then_syntax(cleaned, errors)
    if result is not None and not diagnostics:
        diagnostics = _end_name_errors(result) or _nesting_errors(result)
    if diagnostics:
        compile_errors = CompileErrors(diagnostics)
        compile_errors.incomplete = cleaned.incomplete if cleaned.errors else errors.first_at_end
        raise compile_errors
    return result


def _lexical_then_syntax(cleaned: Cleaned, errors: _SyntaxErrors) -> list[Diagnostic]:
    """The pre-pass's errors and the parser's, less what the parser saw after a broken
    comment or string: that is noise (the input ending inside a comment, say)."""
    if not cleaned.errors:
        return errors.diagnostics
    first = (cleaned.errors[0].pos.line, cleaned.errors[0].pos.col)
    earlier = [d for d in errors.diagnostics if (d.pos.line, d.pos.col) < first and d is not errors.at_end]
    return cleaned.errors + earlier


class _NodeError(Exception):
    """A reduction callback found a malformed literal; ends the parse."""

    def __init__(self, pos: ast.Pos, message: str):
        super().__init__(message)
        self.pos = pos
        self.message = message


# ---------------------------------------------------------------- syntax errors

MAX_ERRORS = 20
# Errors met in all, echoes included: past this the parse stops (random text would otherwise
# restart lark's lexer at every stray character).
MAX_RECOVERIES = 200
MAX_NESTING = 200  # nodes, counted from the root of the tree
# After an error, the next one is reported only when the parser has accepted at
# least this many tokens in between: errors closer than that are its echoes.
QUIET_TOKENS = 3
# Recovery may discard at most this many of the symbols parsed last...
MAX_POPPED = 6
# ...and is sound when the parser then accepts this many more tokens of the input.
SOUND_TOKENS = 6
# Good enough to count tokens between two errors (the lark lexer is slow to restart).
_ROUGH_TOKEN = re.compile(r"""[A-Za-z0-9_]+(\.[0-9]+)?|'[^'\n]*'|"[^"\n]*"|:=|\.\.|<=|>=|<>|\S""")

LITERALS = {"DECIMAL", "OCTAL", "HEX", "CHARCODE", "REAL", "STRING"}
STATEMENT_STARTS = {"IDENT", "IF", "CASE", "WHILE", "REPEAT", "FOR", "LOOP", "EXIT", "RETURN", "WITH"}
DECLARATION_STARTS = {"CONST", "TYPE", "VAR", "PROCEDURE", "BEGIN", "FROM", "IMPORT"}
# Reserved words that only join the parts of a statement: missing, they are easy to name.
CONNECTIVES = ("THEN", "DO", "OF", "TO")
CLOSERS = ("RPAR", "RBRACK", "RBRACE")
TERMINATORS = {"SEMICOLON", "END", "ELSE", "ELSIF", "UNTIL", "BAR", "THEN", "DO", "OF"}
# Terminals a repair never inserts: each opens a construct whose end would then be missing.
OPENERS = {"CASE", "IF", "WHILE", "REPEAT", "FOR", "WITH", "LOOP", "RECORD", "BEGIN", "PROCEDURE", "MODULE"}
OPENERS |= {"DEFINITION", "IMPLEMENTATION", "ARRAY", "SET", "POINTER", "CONST", "TYPE", "VAR"}
OPENERS |= {"FROM", "IMPORT", "EXPORT", "LPAR", "LBRACK", "LBRACE"}
# Symbols a repair never drops: the parser would forget the block (or statement) it is in.
BLOCK_MARKS = {"BEGIN", "END", "PROCEDURE", "MODULE", "IF", "CASE", "WHILE", "REPEAT", "FOR", "WITH"}
BLOCK_MARKS |= {"LOOP", "RECORD", "THEN", "DO", "OF", "ELSE", "ELSIF", "BAR", "UNTIL"}
# The text of an inserted literal.
PLACEHOLDERS = {"DECIMAL": "0", "OCTAL": "0B", "HEX": "0H", "CHARCODE": "0C", "REAL": "0.0", "STRING": "''"}
TERMINAL_WORDS = {
    "IDENT": "identifier",
    "DECIMAL": "number",
    "OCTAL": "number",
    "HEX": "number",
    "CHARCODE": "character code",
    "REAL": "number",
    "STRING": "string",
    "$END": "end of input",
}


@record(frozen=True)
class _Repair:
    """A change to the parse at an error: drop the last `popped` symbols parsed, then
    read the `inserted` terminals, then the offending token unless `skip`."""

    popped: int
    inserted: tuple[str, ...]
    skip: bool = False


class _SyntaxErrors:
    """The parser's on_error handler: describes each error and repairs the parse.

    A repair is used only when the parser then accepts the next few tokens of the
    input; when no repair passes that test the parse stops, since anything reported
    after it would be noise.
    """

    def __init__(self, text: str):
        self.text = text
        self._lines: LineIndex | None = None  # made at the first error
        self.recoveries = 0  # errors met, echoes included (MAX_RECOVERIES)
        self.diagnostics: list[Diagnostic] = []
        self.first_at_end = False  # the first error is that the input ended early
        self.at_end: Diagnostic | None = None  # the error at the end of the input
        self._last: UnexpectedInput | None = None
        self._last_end = -1  # offset after the last error's token

    def add(self, pos: ast.Pos, message: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message))

    def recover(self, error: UnexpectedInput) -> bool:
        """Record error and repair the parse; True to go on parsing.

        (After an illegal character the lexer skips it; after a repair it reads on.)
        """
        self._last = error
        preferred = self._note(error)
        self.recoveries += 1
        if len(self.diagnostics) >= MAX_ERRORS or self.recoveries >= MAX_RECOVERIES:
            return False
        if isinstance(error, UnexpectedCharacters):
            return True
        assert isinstance(error, UnexpectedToken)  # the other kind of UnexpectedInput (lalr.py)
        if error.token.type == "$END":
            return False
        repair = _first_sound_repair(error, preferred)
        if repair is None:
            return False
        _apply(error, repair)
        return True

    def stop(self, error: UnexpectedInput) -> None:
        """The parse ended with error (unrecovered, or too many errors)."""
        if error is not self._last:
            self._note(error)

    def _note(self, error: UnexpectedInput) -> _Repair | None:
        """Record the diagnostic of error; return the repair its message suggests."""
        if isinstance(error, UnexpectedCharacters):
            offset = error.pos_in_stream
            self._record(offset, offset + 1, _illegal_character(error.char))
            return None
        if not isinstance(error, UnexpectedToken) or error.token.type == "$END":
            self._record_end(error)
            return None
        if error.parser is None:  # raised outside the parse loop (by a repair): no state to study
            self._record(error.token.start_pos, error.token.end_pos, f"unexpected {_shown(error.token)}")
            return None
        word = _lower_case_reserved_word(error)
        if word is not None:
            message = f"unexpected '{word}': reserved words are upper case, write '{word.upper()}'"
            self._record(word.start_pos, word.end_pos, message)
            if word is error.token:
                return _Repair(0, (word.upper(),), skip=True)
            return _Repair(1, (word.upper(),))
        message, missing = self._describe(error)
        self._record(error.token.start_pos, error.token.end_pos, message)
        return None if missing is None else _Repair(0, tuple(missing))

    def position(self, offset: int) -> ast.Pos:
        if self._lines is None:
            self._lines = LineIndex(self.text)
        return self._lines.position(offset)

    def _record(self, start: int, end: int, message: str) -> None:
        echo = self._is_echo(start)
        self._last_end = end
        if not echo:
            self.add(self.position(start), message)

    def _record_end(self, error: UnexpectedInput) -> None:
        end = len(self.text.rstrip())
        if not self.diagnostics:
            self.first_at_end = True
        elif self._is_echo(end):
            return
        parser = getattr(error, "parser", None)
        values = parser.parser_state.value_stack if parser is not None else []
        assert isinstance(error, UnexpectedToken)  # (an UnexpectedCharacters never ends here)
        expected = error.expected
        self.at_end = Diagnostic(self.position(end), _describe_end(expected, values))
        self.diagnostics.append(self.at_end)

    def _is_echo(self, offset: int) -> bool:
        """Whether an error at offset follows the last one too closely to be news:
        on the same line, or less than QUIET_TOKENS tokens after it."""
        if self._last_end < 0:
            return False
        if offset < self._last_end or self.position(offset).line == self.diagnostics[-1].pos.line:
            return True
        between = _ROUGH_TOKEN.finditer(self.text, self._last_end, offset)
        return sum(1 for _ in islice(between, QUIET_TOKENS)) < QUIET_TOKENS

    def _describe(self, error: UnexpectedToken) -> tuple[str, list[str] | None]:
        """The message for an unexpected token, and terminals whose insertion recovers."""
        token = error.token
        state = _state(error)
        expected = _expected(error)
        after = state.value_stack[-1] if state.value_stack else None
        shown = _shown(token)
        if _glued_to_number(after, token):
            return f"malformed number '{after}{token}'", None
        for missing, guess in self._guesses(token, expected, after):
            if not guess:
                continue
            for insertion in _insertions(missing):
                if _accepts(state, state.state_stack, [*insertion, token.type]):
                    opened = _open_construct(state.value_stack) if missing == "END" else ""
                    return f"missing {_spelling(missing)}{opened}", insertion
        if "ASSIGN" in expected and "LPAR" in expected:
            return f"expected ':=' or '(' after a designator, found {shown}", None
        if expected == {"$END"}:
            return f"unexpected {shown} after the end of the module", None
        words = sorted(_spelling(t) for t in expected)
        if len(words) <= 3:
            return f"expected {' or '.join(words)}, found {shown}", None
        return f"unexpected {shown}", None

    @staticmethod
    def _guesses(token: Token, expected: set[str], after: Any):
        """(terminal, whether it plausibly is what is missing before token), most likely first."""
        kind = token.type
        starts_item = kind in STATEMENT_STARTS or kind in DECLARATION_STARTS
        # `IF ... END P`: that END closed the IF, so the procedure's END is missing.
        end_name = isinstance(after, Token) and after.type == "END" and after.line == token.line
        yield "END", end_name and kind == "IDENT" and "IDENT" not in expected
        yield "END", "END" in expected and kind in DECLARATION_STARTS
        yield "SEMICOLON", "SEMICOLON" in expected and starts_item
        for word in CONNECTIVES:
            yield word, word in expected and (kind in STATEMENT_STARTS or kind in LITERALS)
        for closer in CLOSERS:
            yield closer, closer in expected and kind in TERMINATORS
        yield "BAR", "BAR" in expected and kind in LITERALS  # CASE x OF 1: ... ; 2: ...


def _expected(error: UnexpectedToken) -> set[str]:
    """The terminals the parser can shift where the error is.

    (LALR merges states, so some of those lark lists fail after a reduction or two.)
    """
    state = _state(error)
    return {kind for kind in error.expected if _accepts(state, state.state_stack, [kind])}


def _state(error: UnexpectedToken) -> ParserState:
    """The automaton stopped at the error."""
    assert error.parser is not None
    return error.parser.parser_state


def _first_sound_repair(error: UnexpectedToken, preferred: _Repair | None) -> _Repair | None:
    """The first candidate repair after which the parser accepts the next tokens."""
    state = _state(error)
    ahead = _lookahead(error, SOUND_TOKENS)
    for repair in _candidate_repairs(error, preferred):
        stack = state.state_stack[: len(state.state_stack) - repair.popped]
        kinds = [*repair.inserted, *([] if repair.skip else [error.token.type]), *ahead]
        if _accepts(state, stack, kinds):
            return repair
    return None


def _candidate_repairs(error: UnexpectedToken, preferred: _Repair | None):
    """Repairs to try, the likeliest first: the message's, then the classic ones."""
    if preferred is not None:
        yield preferred
    values = _state(error).value_stack
    for popped in range(1, min(MAX_POPPED, len(values)) + 1):
        if _opens_block(values[-popped]):
            break  # dropping it would make the parser forget a procedure, IF, ...
        yield _Repair(popped, ())  # `a := b + ;`: drop the `+`
    yield _Repair(0, (), skip=True)  # drop the token
    # Inserting what opens a construct would make the parser expect its end.
    fillers = sorted(_expected(error) - OPENERS - {"$END"})
    yield from (_Repair(0, (kind,)) for kind in fillers)  # insert a terminal
    yield from (_Repair(0, (kind,), skip=True) for kind in fillers)  # replace the token


def _opens_block(value: Any) -> bool:
    """Whether a parsed symbol opens or structures a block that an END closes."""
    if isinstance(value, Token):
        return value.type in BLOCK_MARKS
    return isinstance(value, ast.ProcHeading)


def _lookahead(error: UnexpectedToken, count: int) -> list[str]:
    """The kinds of the (at most count) tokens after the offending one; $END if the input ends."""
    from copy import copy  # (here: only a syntax error looks ahead; the import costs a start 0.6 ms)

    assert error.parser is not None
    thread = copy(error.parser.lexer_thread)
    kinds: list[str] = []
    try:
        for token in thread.lex():
            kinds.append(token.type)
            if len(kinds) == count:
                return kinds
    except UnexpectedCharacters:  # an error of its own, ahead
        return kinds
    return [*kinds, "$END"]


def _apply(error: UnexpectedToken, repair: _Repair) -> None:
    parser = error.parser
    assert parser is not None
    state = parser.parser_state
    if repair.popped:
        del state.state_stack[-repair.popped :]
        del state.value_stack[-repair.popped :]
    for kind in repair.inserted:
        parser.feed_token(Token.new_borrow_pos(kind, _placeholder(kind, state.value_stack), error.token))
    if not repair.skip:
        parser.feed_token(error.token)


def _placeholder(kind: str, values: list) -> str:
    """The text of an inserted token (the AST of a broken input is thrown away anyway)."""
    if kind == "IDENT":  # `END P;` inserted: the name of the procedure being parsed
        return _open_procedure_name(values)
    return PLACEHOLDERS.get(kind) or _spelling(kind).strip("'")


def _glued_to_number(before: Any, token: Token) -> bool:
    """`0ffH`, `19B`, `1.5e3`: a number the lexer read as a shorter number and a name."""
    return (
        isinstance(before, Token)
        and before.type in LITERALS
        and before.type != "STRING"
        and token.type == "IDENT"
        and before.end_pos == token.start_pos
    )


def _insertions(missing: str):
    """The token sequences that may be missing where missing is, shortest first."""
    yield [missing]
    yield [missing, "SEMICOLON"]  # `RECORD ... VAR`: the record's END and the ';' after it
    if missing == "END":
        yield ["END", "IDENT", "SEMICOLON"]  # `PROCEDURE P ... PROCEDURE Q`: END P; is missing


def _open_procedure_name(values: list) -> str:
    for value in reversed(values):
        if isinstance(value, ast.ProcHeading):
            return value.name.name
    return "_"


def _accepts(state: ParserState, state_stack: list[int], kinds: list[str]) -> bool:
    """Whether the LALR automaton would shift tokens of these kinds in turn ($END: accept).

    Runs the parse table of state (lalr.ParseTable) on a copy of the state stack only,
    so no callback runs.
    """
    actions, rules, stack = state.table.actions, state.table.rules, list(state_stack)
    for kind in kinds:
        while True:
            action = actions[stack[-1]].get(kind)
            if action is None:
                return False
            if action >= 0:  # shift
                stack.append(action)
                break
            rule = rules[-action - 1]  # reduce, then go
            if rule.size:
                del stack[-rule.size :]
            stack.append(actions[stack[-1]][rule.origin])
            if kind == "$END" and stack[-1] == state.end_state:
                break
    return True


def _lower_case_reserved_word(error: UnexpectedToken) -> Token | None:
    """The identifier at or just before the error that, in upper case, repairs the parse.

    `if x > 0 THEN`: the parse fails at x, but the mistake is `if`.
    """
    state, token = _state(error), error.token
    stack = state.state_stack
    if _is_reserved_in_lower_case(token) and _accepts(state, stack, [token.upper()]):
        return token
    before = state.value_stack[-1] if state.value_stack else None
    if (
        before is not None
        and _is_reserved_in_lower_case(before)
        and _accepts(state, stack[:-1], [before.upper(), token.type])
    ):
        return before
    return None


def _is_reserved_in_lower_case(value: Any) -> bool:
    return (
        isinstance(value, Token)
        and value.type == "IDENT"
        and value != value.upper()
        and value.upper() in _reserved_words()
    )


@functools.cache
def _reserved_words() -> frozenset[str]:
    patterns = _tables().PATTERNS
    return frozenset(name for name, text in patterns.items() if name.isalpha() and text == name)


def _describe_end(expected: set[str], values: list) -> str:
    if "END" in expected:
        return f"missing 'END'{_open_construct(values)}"
    if "DOT" in expected:
        return "missing '.' after the module's END name"
    return "unexpected end of input"


# The constructs an END closes, as their first token on the parser's value stack.
END_OPENERS = {"IF", "WHILE", "FOR", "CASE", "WITH", "LOOP", "RECORD", "MODULE"}


def _open_construct(values: list) -> str:
    """' for the WHILE opened at line 12': the innermost construct still open on the parser's
    value stack (a finished one is reduced to its node there), which the missing END would close."""
    for i in range(len(values) - 1, -1, -1):
        value = values[i]
        if isinstance(value, ast.ProcHeading):
            return f" for PROCEDURE {value.name.name} opened at line {value.name.pos.line}"
        if isinstance(value, Token) and value.type in END_OPENERS:
            if value.type == "MODULE":
                name = values[i + 1] if i + 1 < len(values) else None
                named = f" {name.name}" if isinstance(name, ast.Ident) else ""
                return f" for MODULE{named} opened at line {value.line}"
            return f" for the {value.type} opened at line {value.line}"
    return ""


def _illegal_character(char: str) -> str:
    if char in "'\"":
        return "unterminated string"
    if char.isprintable():
        return f"illegal character '{char}'"
    return f"illegal character (code {ord(char)})"


def _shown(token: Token) -> str:
    text = str(token) if len(token) <= 24 else f"{token[:20]}..."
    return text if token.type == "STRING" else f"'{text}'"


@functools.cache
def _spelling(terminal: str) -> str:
    """How an expected terminal is named in a message: 'END', ';', identifier."""
    if terminal in TERMINAL_WORDS:
        return TERMINAL_WORDS[terminal]
    text = _tables().PATTERNS.get(terminal)
    return terminal if text is None else f"'{text}'"


def _end_name_errors(unit: Any) -> list[Diagnostic]:
    """Each module and procedure must end with its own name (gm2 checks this in its parser)."""
    errors: list[Diagnostic] = []
    if isinstance(unit, list):  # the items of a REPL input
        pending = [unit]
    else:
        _check_end_name(unit.name, unit.end_name, errors)
        pending = [unit.decls]
    while pending:  # procedures nest: walk them without recursion
        for decl in pending.pop():
            if isinstance(decl, ast.ProcDecl):
                _check_end_name(decl.heading.name, decl.end_name, errors)
                pending.append(decl.decls)
            elif isinstance(decl, ast.LocalModule):
                _check_end_name(decl.name, decl.end_name, errors)
                pending.append(decl.decls)
    return errors


def _nesting_errors(unit: Any) -> list[Diagnostic]:
    """An error if the tree is deeper than MAX_NESTING nodes.

    The checker and compiler walk the tree recursively; this bound keeps them far from
    Python's recursion limit (no real program nests 100 deep; fuzzers and generators do).
    """
    pending: list[tuple[Any, float]] = [(unit, 0.0)]
    while pending:
        value, depth = pending.pop()
        if isinstance(value, ast.Node):
            if depth > MAX_NESTING:
                return [Diagnostic(value.pos, f"nesting too deep (more than {MAX_NESTING} levels)")]
            for child in vars(value).values():
                if isinstance(child, _BRANCHES):
                    pending.append((child, depth + _step(value, child)))
        else:  # a list or tuple of nodes (and of lists and tuples)
            for item in value:
                if isinstance(item, _BRANCHES):
                    pending.append((item, depth))
    return []


_BRANCHES = (ast.Node, list, tuple)
# A flat expression (a + b + c ..., left-associative) is a chain of Binary nodes down the left;
# each link costs the checker and the compiler a little recursion, not a level of nesting:
# 1,000 operands count as MAX_NESTING levels.
CHAIN_STEP = MAX_NESTING / 1000


def _step(parent: ast.Node, child: Any) -> float:
    if isinstance(parent, ast.Binary) and isinstance(child, ast.Binary) and child is parent.left:
        return CHAIN_STEP
    return 1.0


def _check_end_name(name: ast.Ident, end: ast.Ident, errors: list[Diagnostic]) -> None:
    if end.name != name.name:
        errors.append(Diagnostic(end.pos, f"END name '{end.name}' does not match '{name.name}'"))


# ---------------------------------------------------------------- building the AST


def _pos(token: Token) -> ast.Pos:
    return ast.Pos(token.line, token.column)


@record
class _Block:
    decls: list[ast.Decl]
    body: list[ast.Stmt] | None


@record
class _Export:
    qualified: bool
    names: list[ast.Ident]


# The spellings the AST uses for operators with two spellings.
_OPERATOR_NAMES = {"&": "AND", "<>": "#", "~": "NOT"}


class _Builder:
    """One method per grammar rule (or alias): the children in, the AST node out."""

    # ---- names

    def ident(self, token):
        return ast.Ident(_pos(token), str(token))

    def ident_list(self, *idents):
        return list(idents)

    def qualident(self, *tokens):
        return ast.QualIdent(_pos(tokens[0]), [str(t) for t in tokens])

    # ---- compilation units

    def module(self, keyword, name, _priority, *rest):
        *imports, block, end_name = rest
        return ast.Module(_pos(keyword), name, imports, block.decls, block.body, end_name)

    def implementation_module(self, keyword, name, _priority, *rest):
        unit = self.module(keyword, name, _priority, *rest)
        unit.implementation = True
        return unit

    def priority(self, _value):
        return None

    def definition(self, keyword, name, *rest):
        *items, end_name = rest
        imports = [i for i in items if isinstance(i, ast.Import)]
        decls = [d for d in items if isinstance(d, ast.Decl)]  # an EXPORT list (PIM 2) says nothing more
        return ast.DefinitionModule(_pos(keyword), name, imports, decls, end_name)

    def export(self, qualified, names):
        return _Export(qualified is not None, names)

    def local_module(self, keyword, name, _priority, *rest):
        *items, block, end_name = rest
        imports = [i for i in items if isinstance(i, ast.Import)]
        export = next((i for i in items if isinstance(i, _Export)), _Export(False, []))
        return ast.LocalModule(
            _pos(keyword), name, imports, export.names, export.qualified, block.decls, block.body, end_name
        )

    def from_import(self, keyword, module, names):
        return ast.Import(_pos(keyword), module, names)

    def plain_import(self, keyword, names):
        return ast.Import(_pos(keyword), None, names)

    def repl(self, *items):
        return list(items)

    # ---- declarations

    def block(self, *children):
        *decls, body = children
        return _Block(decls, body)

    def const_decl(self, name, value):
        return ast.ConstDecl(name.pos, name, value)

    def type_decl(self, name, typ):
        return ast.TypeDecl(name.pos, name, typ)

    opaque_or_type_decl = type_decl

    def var_decl(self, names, typ):
        return ast.VarDecl(names[0].pos, names, typ)

    def proc_decl(self, heading, block, end_name):
        return ast.ProcDecl(heading.pos, heading, block.decls, block.body, end_name)

    def proc_forward(self, heading):
        return ast.ProcForward(heading.pos, heading)

    def proc_heading(self, keyword, name, formals):
        params, result = formals if formals is not None else ([], None)
        return ast.ProcHeading(_pos(keyword), name, params, result)

    def formal_params(self, *children):
        if children and isinstance(children[-1], ast.QualIdent):
            return list(children[:-1]), children[-1]
        return list(children), None

    def fp_section(self, var, names, typ):
        pos = _pos(var) if var is not None else names[0].pos
        return ast.FormalParam(pos, names, var is not None, typ)

    def formal_type(self, name):
        return ast.FormalType(name.pos, False, name)

    def open_array_type(self, keyword, name):
        return ast.FormalType(_pos(keyword), True, name)

    # ---- types

    def named_type(self, name):
        return ast.NamedType(name.pos, name)

    def enum_type(self, paren, names):
        return ast.EnumType(_pos(paren), names)

    def subrange_type(self, bracket, lo, hi):
        return ast.SubrangeType(_pos(bracket), None, lo, hi)

    def based_subrange_type(self, base, lo, hi):
        return ast.SubrangeType(base.pos, base, lo, hi)

    def array_type(self, keyword, *types):
        return ast.ArrayType(_pos(keyword), list(types[:-1]), types[-1])

    def record_type(self, keyword, fields):
        return ast.RecordType(_pos(keyword), fields)

    def field_list_seq(self, *fields):
        return list(fields)

    def fields(self, names, typ):
        return ast.FieldList(names[0].pos, names, typ)

    def variant_part(self, keyword, tag, tag_type, *rest):
        *variants, else_fields = rest
        return ast.VariantPart(_pos(keyword), tag, tag_type, [v for v in variants if v], else_fields)

    def untagged_variant_part(self, keyword, tag_type, *rest):
        return self.variant_part(keyword, None, tag_type, *rest)

    def variant(self, labels=None, fields=None):
        return None if labels is None else (labels, fields)

    def set_type(self, keyword, base):
        return ast.SetType(_pos(keyword), base)

    def pointer_type(self, keyword, target):
        return ast.PointerType(_pos(keyword), target)

    def proc_type(self, keyword, formals):
        params, result = formals if formals is not None else ([], None)
        return ast.ProcType(_pos(keyword), params, result)

    def formal_type_list(self, *children):
        return self.formal_params(*children)

    def formal_type_item(self, var, typ):
        return (var is not None, typ)

    # ---- statements

    def stmt_seq(self, *statements):
        return list(statements)

    def assign(self, target, value):
        return ast.Assign(target.pos, target, value)

    def proc_call(self, proc, args):
        return ast.ProcCall(proc.pos, proc, args)

    def actual_params(self, args):
        return args if args is not None else []

    def if_stmt(self, keyword, cond, body, *rest):
        *elsifs, else_body = rest
        return ast.If(_pos(keyword), [(cond, body), *elsifs], else_body)

    def elsif(self, cond, body):
        return (cond, body)

    def case_stmt(self, keyword, expr, *rest):
        *arms, else_body = rest
        return ast.Case(_pos(keyword), expr, arms, else_body)

    def case_arm(self, labels, body):
        return ast.CaseArm(labels[0].pos, labels, body)

    def case_label_list(self, *labels):
        return list(labels)

    def case_label(self, lo, hi):
        return ast.CaseLabel(lo.pos, lo, hi)

    def while_stmt(self, keyword, cond, body):
        return ast.While(_pos(keyword), cond, body)

    def repeat_stmt(self, keyword, body, cond):
        return ast.Repeat(_pos(keyword), body, cond)

    def for_stmt(self, keyword, var, start, stop, step, body):
        return ast.For(_pos(keyword), ast.Name(_pos(var), str(var)), start, stop, step, body)

    def loop_stmt(self, keyword, body):
        return ast.Loop(_pos(keyword), body)

    def exit_stmt(self, keyword):
        return ast.Exit(_pos(keyword))

    def return_stmt(self, keyword, value):
        return ast.Return(_pos(keyword), value)

    def with_stmt(self, keyword, record, body):
        return ast.With(_pos(keyword), record, body)

    # ---- expressions

    def binary(self, left, op, right):
        return ast.Binary(left.pos, _OPERATOR_NAMES.get(op, str(op)), left, right)

    def unary(self, op, operand):
        return ast.Unary(_pos(op), _OPERATOR_NAMES.get(op, str(op)), operand)

    def _operator(self, token):
        return token

    rel_op = add_op = mul_op = sign = not_op = _operator

    def decimal(self, token):
        return ast.IntLit(_pos(token), _integer(token, token, 10))

    def octal(self, token):
        return ast.IntLit(_pos(token), _integer(token, token[:-1], 8))

    def hex(self, token):
        return ast.IntLit(_pos(token), _integer(token, token[:-1], 16))

    def char_code(self, token):
        code = _integer(token, token[:-1], 8)
        if code > 0o377:
            raise _NodeError(_pos(token), f"character code {token} is out of range (0C..377C)")
        return ast.CharLit(_pos(token), chr(code))

    def real(self, token):
        return ast.RealLit(_pos(token), float(token))

    def string(self, token):
        return ast.StringLit(_pos(token), str(token)[1:-1])

    def set_cons(self, type_name, brace, *elements):
        if type_name is None:
            return ast.SetLit(_pos(brace), None, list(elements))
        return ast.SetLit(type_name.pos, _qualident(type_name), list(elements))

    def set_elem(self, lo, hi):
        return ast.SetElem(lo.pos, lo, hi)

    def name(self, token):
        return ast.Name(_pos(token), str(token))

    def field(self, base, token):
        return ast.Field(base.pos, base, str(token))

    def index(self, base, indices):
        return ast.Index(base.pos, base, indices)

    def deref(self, base):
        return ast.Deref(base.pos, base)

    def call(self, func, args):
        return ast.Call(func.pos, func, args)

    def exp_list(self, *exprs):
        return list(exprs)


def _integer(token: Token, digits: str, base: int) -> int:
    try:
        return int(digits, base)
    except ValueError:  # Python refuses to convert thousands of decimal digits
        raise _NodeError(_pos(token), f"number '{token[:20]}...' is too long") from None


def _qualident(designator: ast.Name | ast.Field) -> ast.QualIdent:
    """The type name before a set constructor, T{...} or M.T{...}, as a QualIdent."""
    parts = []
    while isinstance(designator, ast.Field):
        parts.append(designator.name)
        base = designator.base
        assert isinstance(base, ast.Name | ast.Field)  # a set's type name: M.T at most
        designator = base
    parts.append(designator.name)
    return ast.QualIdent(designator.pos, parts[::-1])
