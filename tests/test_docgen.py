"""docs/reference.md is generated from the native modules' INTERFACE texts and cannot drift."""

from __future__ import annotations

from pathlib import Path

from april_lang import docgen
from april_lang.stdlib import registry
from april_lang.stdlib.native import NativeModule

ROOT = Path(__file__).resolve().parent.parent


def test_the_committed_reference_is_a_fresh_generation() -> None:
    committed = (ROOT / "docs/reference.md").read_text(encoding="utf-8")
    assert committed == docgen.reference(), "regenerate: python -m april_lang.docgen > docs/reference.md"


def test_every_exported_name_has_a_meaning_and_every_meaning_a_name() -> None:
    for name in registry():
        exported = {e.name for e in docgen.exported(registry()[name])}
        meanings = set(docgen.MEANINGS.get(name, {}))
        assert exported - meanings == set(), f"{name}: names without a meaning in docgen.MEANINGS"
        assert meanings - exported == set(), f"{name}: meanings of names the interface does not export"


def test_each_module_shows_its_interface_text_and_a_row_per_name() -> None:
    text = docgen.reference()
    for name in registry():
        mod = registry()[name]
        assert f"## {name}\n" in text
        assert f"DEFINITION MODULE {name};" in text
        for e in docgen.exported(mod):
            assert f"| `{e.name}` | `{e.declaration}`" in text


def test_declarations_are_sliced_from_the_interface_with_their_comments() -> None:
    mod = NativeModule(
        "Demo",
        "DEFINITION MODULE Demo;\n"
        "  TYPE COLOUR = (Red,\n    Green);  (* two lines *)\n"
        "  VAR a, b: INTEGER;\n"
        "  PROCEDURE P(x: REAL; (* inside *) VAR y: COLOUR): BOOLEAN;\n"
        "END Demo.\n",
        {},
    )
    entries = {e.name: e for e in docgen.exported(mod)}
    assert entries["COLOUR"].declaration == "TYPE COLOUR = (Red, Green)"
    assert entries["COLOUR"].comment == "two lines"
    assert entries["b"].declaration == "VAR b: INTEGER"
    assert entries["P"].declaration == "PROCEDURE P(x: REAL; VAR y: COLOUR): BOOLEAN"
    assert entries["P"].comment == ""
