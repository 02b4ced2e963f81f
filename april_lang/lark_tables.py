"""The one module that uses lark: it turns grammar/modula2.lark into the tables of grammar/tables.py,
which the parser's engine (lalr.py) runs without lark.

    python -m april_lang.lark_tables        rewrite grammar/tables.py from the grammar

lark computes the LALR(1) automaton, the order in which its basic lexer tries the terminals, the
reserved words it re-types from identifiers, and how each rule's children become the arguments of
its callback (placeholders for missing [optional] parts, _rules spliced, anonymous tokens dropped).
Those answers are read from lark's internals (the parse table of its LALR analysis, its lexer's
scanner, its tree builder's child filters), which change between lark's releases: LARK_VERSIONS is
the range this module is known to work with, and pyproject.toml requires the same range. The
tables' states are renumbered in a canonical order, so that the same grammar gives the same file.

tests/test_parse_tables.py checks that grammar/tables.py is what this module makes of the grammar
now. If the grammar was changed and the tables were not remade, the parser builds them here, in
memory, at each start (slower; the test says to run the command above).
"""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Any

LARK_VERSIONS = ">=1.1.9,<1.4"  # tried: 1.1.9, 1.2.2, 1.3.1; pyproject.toml requires the same
GRAMMAR = Path(__file__).parent / "grammar" / "modula2.lark"
TABLES = Path(__file__).parent / "grammar" / "tables.py"
STARTS = ("module", "definition", "repl")


def build(grammar_text: str) -> SimpleNamespace:
    """The tables of a grammar, as grammar/tables.py holds them (a namespace of the same names)."""
    from lark import Lark
    from lark.lexer import PatternStr
    from lark.parse_tree_builder import maybe_create_child_filter
    from lark.parsers.lalr_analysis import Shift

    lark = Lark(grammar_text, parser="lalr", lexer="basic", start=list(STARTS), maybe_placeholders=True)
    lexer = lark.parser.lexer  # lark's BasicLexer
    scanner = lexer.scanner  # the terminals in the order lark tries them (built on first use)
    retype = {
        str(name): {str(t.pattern.value): str(t.name) for t in callback.scanner.terminals}
        for name, callback in lexer.callback.items()
    }
    for name, callback in lexer.callback.items():
        assert all(isinstance(t.pattern, PatternStr) for t in callback.scanner.terminals), name
    table = lark.parser.parser.parser.parse_table
    rule_index = {id(rule): i for i, rule in enumerate(lark.rules)}
    order = canonical_order(table, Shift)

    def action(what: Any, arg: Any) -> int:
        if what is Shift:
            return order[arg]
        return -1 - rule_index[id(arg)]

    actions = [
        dict(sorted((str(k), action(*v)) for k, v in table.states[old].items()))
        for old in sorted(order, key=order.__getitem__)
    ]
    rules = [rule_shape(rule, maybe_create_child_filter) for rule in lark.rules]
    return SimpleNamespace(
        LARK_VERSION=lark_version(),
        GRAMMAR=grammar_text,
        TOKENS=[(str(t.name), str(t.pattern.to_regexp())) for t in scanner.terminals],
        RETYPE=retype,
        IGNORE=frozenset(str(t) for t in lexer.ignore_types),
        NEWLINES=frozenset(str(t) for t in lexer.newline_types),
        PATTERNS={str(t.name): str(t.pattern.value) for t in lark.terminals},
        START={s: order[table.start_states[s]] for s in STARTS},
        END={s: order[table.end_states[s]] for s in STARTS},
        RULES=rules,
        ACTIONS=actions,
    )


def canonical_order(table: Any, shift: Any) -> dict[int, int]:
    """lark's state numbers -> numbers in the order a breadth-first walk from the start states
    meets them, moves taken in the order of their symbols' names."""
    order: dict[int, int] = {}
    queue = [table.start_states[s] for s in STARTS]
    while queue:
        state = queue.pop(0)
        if state in order:
            continue
        order[state] = len(order)
        for symbol in sorted(table.states[state]):
            what, arg = table.states[state][symbol]
            if what is shift and arg not in order:
                queue.append(arg)
    for state in table.states:  # (none is unreachable; kept in any case)
        order.setdefault(state, len(order))
    return order


def rule_shape(rule: Any, child_filter: Any) -> tuple:
    """(origin, size, callback name, expand1, include, nones) of a rule: see lalr.rule_builder."""
    options = rule.options
    name = rule.alias or options.template_source or rule.origin.name
    spliced = name.startswith("_") and not rule.alias
    expand1 = bool(options.expand1) and not rule.alias
    made = child_filter(rule.expansion, options.keep_all_tokens, False, options.empty_indices)
    if made is None:  # the children as they are
        include, nones = None, 0
    elif len(made.args) == 2:  # lark's ChildFilterLALR: (index, splice, nones) and trailing nones
        include, nones = tuple(tuple(x) for x in made.args[0]), made.args[1]
    else:  # ChildFilterLALR_NoPlaceholders: (index, splice)
        include, nones = tuple((i, splice, 0) for i, splice in made.args[0]), 0
    return (
        str(rule.origin.name),
        len(rule.expansion),
        None if spliced else str(name),
        expand1,
        include,
        nones,
    )


def check_builder(tables: Any, builder: type) -> list[str]:
    """The rules whose values the builder cannot make (no method, not spliced, not of one child)."""
    missing = []
    for origin, _size, name, expand1, _include, _nones in tables.RULES:
        if name is not None and not hasattr(builder, name) and not expand1:
            missing.append(f"{origin} -> {name}")
    return missing


def lark_version() -> str:
    import lark

    return lark.__version__


def source(tables: SimpleNamespace) -> str:
    """grammar/tables.py's text."""
    lines = [
        '"""The parse tables of grammar/modula2.lark, made by april_lang/lark_tables.py: do not edit.',
        "",
        "Remake them after changing the grammar: python -m april_lang.lark_tables",
        '"""',
        "",
        "# ruff: noqa",
        f"LARK_VERSION = {tables.LARK_VERSION!r}",
        "# The grammar these tables were made from (the parser compares it with the grammar file).",
        f"GRAMMAR = {tables.GRAMMAR!r}",
        "# The lexer: the terminals in the order they are tried, with their regular expressions.",
        f"TOKENS = {tables.TOKENS!r}",
        "# Tokens of these terminals whose text is a reserved word are of the reserved word's terminal.",
        f"RETYPE = {tables.RETYPE!r}",
        f"IGNORE = frozenset({sorted(tables.IGNORE)!r})",
        f"NEWLINES = frozenset({sorted(tables.NEWLINES)!r})  # terminals that may span lines",
        "# Each terminal's pattern as the grammar writes it (for messages: 'END', ';').",
        f"PATTERNS = {dict(sorted(tables.PATTERNS.items()))!r}",
        f"START = {tables.START!r}",
        f"END = {tables.END!r}",
        "# (origin, symbols, callback or None for a _rule, ?rule, children kept, placeholders after them)",
        "RULES = [",
        *(f"    {rule!r}," for rule in tables.RULES),
        "]",
        "# ACTIONS[state][symbol]: n >= 0 shift (or go) to state n, n < 0 reduce by RULES[-n - 1].",
        "ACTIONS = [",
        *(f"    {row!r}," for row in tables.ACTIONS),
        "]",
    ]
    return "\n".join(lines) + "\n"


def main() -> int:
    tables = build(GRAMMAR.read_text(encoding="utf-8"))
    TABLES.write_text(source(tables), encoding="utf-8")
    print(f"{TABLES}: {len(tables.ACTIONS)} states, {len(tables.RULES)} rules (lark {tables.LARK_VERSION})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
