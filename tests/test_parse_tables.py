"""The parser's tables and engine: grammar/tables.py is what lark makes of the grammar now, lark is
the version range lark_tables.py works with, the engine (lalr.py) parses as lark does, and a run
neither writes a cache nor loads one (no file anyone else could have written is ever unpickled)."""

from __future__ import annotations

import os
import pickle
import random
import subprocess
import sys
import tomllib
from pathlib import Path

import lark
import pytest

from april_lang import lalr, lark_tables
from april_lang.grammar import tables
from april_lang.parser import _Builder, _tables

ROOT = Path(__file__).resolve().parents[1]
HELLO = ROOT / "programs" / "hello.april"
PROGRAMS = sorted((ROOT / "programs").glob("*.april"))


def without_version(text: str) -> str:
    return "\n".join(line for line in text.splitlines() if not line.startswith("LARK_VERSION ="))


def test_the_tables_are_what_lark_makes_of_the_grammar():
    made = lark_tables.source(lark_tables.build(lark_tables.GRAMMAR.read_text(encoding="utf-8")))
    message = "grammar/tables.py is stale: python -m april_lang.lark_tables"
    assert without_version(made) == without_version(lark_tables.TABLES.read_text(encoding="utf-8")), message
    assert _tables() is tables  # and the parser uses them as they are
    assert lark_tables.check_builder(tables, _Builder) == []  # a callback for every rule


def version(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in text.split(".")[:3] if part.isdigit())


def test_lark_is_in_the_range_the_adapter_works_with_and_pyproject_requires_it():
    requirement = f"lark{lark_tables.LARK_VERSIONS}"
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert requirement in project["dependencies"]
    for bound in lark_tables.LARK_VERSIONS.split(","):
        if bound.startswith(">="):
            assert version(lark.__version__) >= version(bound[2:]), bound
        else:
            assert bound.startswith("<") and version(lark.__version__) < version(bound[1:]), bound


def test_stale_tables_are_made_again_in_memory():
    """A grammar changed without remaking grammar/tables.py: the tables lark makes now work."""
    made = lark_tables.build(lark_tables.GRAMMAR.read_text(encoding="utf-8") + "\n// changed\n")
    tree = lalr.Parser(made, _Builder()).parse("MODULE hello; BEGIN x := 1 END hello.", "module")
    assert tree.name.name == "hello" and len(tree.body) == 1


# ---------------------------------------------------------------- the engine against lark


def lark_parser():
    methods = {k: v for k, v in vars(_Builder).items() if callable(v) and not k.startswith("__")}
    builder = lark.v_args(inline=True)(type("LarkBuilder", (lark.Transformer,), methods))
    return lark.Lark.open(
        str(lark_tables.GRAMMAR), parser="lalr", lexer="basic", start=list(lark_tables.STARTS),
        transformer=builder(), maybe_placeholders=True,
    )  # fmt: skip


def blanked(path: Path) -> str:
    from april_lang.comments import blank_comments

    return blank_comments(path.read_text(encoding="utf-8"), cut_illegal=True).text


def first_error(parse, text: str, start: str) -> tuple:
    """What a parse without repairs does with text: its tree, or where and how it failed."""
    try:
        return ("tree", repr(parse(text, start)))
    except (lark.exceptions.UnexpectedCharacters, lalr.UnexpectedCharacters) as e:
        return ("characters", e.pos_in_stream, e.line, e.column, e.char)
    except (lark.exceptions.UnexpectedToken, lalr.UnexpectedToken) as e:
        t = e.token
        end = None if t.type == "$END" else t.end_pos  # (lark leaves an empty input's end position None)
        return ("token", t.type, str(t), t.start_pos, t.line, t.column, end, sorted(e.expected))


def test_the_engine_parses_and_fails_as_lark_does():
    reference = lark_parser()
    ours = lalr.Parser(tables, _Builder())
    rng = random.Random(16)
    texts = [blanked(p) for p in PROGRAMS]
    for text in texts[:]:
        words = text.split(" ")
        for _ in range(20):  # a word dropped, doubled or swapped: most fail somewhere
            i, j = rng.randrange(len(words)), rng.randrange(len(words))
            changed = words[:]
            changed[i], changed[j] = changed[j], changed[i] + rng.choice(["", " ", ";", "(", "END "])
            texts.append(" ".join(changed))
    texts += ["", "MODULE", "MODULE m; BEGIN x := 1 $ 2 END m.", "MODULE m;\n  BEGIN\n x := 'a"]
    for start in lark_tables.STARTS:
        for text in texts:
            theirs = first_error(lambda s, at: reference.parse(s, start=at), text, start)
            assert first_error(ours.parse, text, start) == theirs, (start, text)


# ---------------------------------------------------------------- no cache


class Planted:
    """What an attacker pickles: loading it writes a marker file."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (exec, (f"open({str(self.marker)!r}, 'w').write('pwned')",))


def test_a_run_writes_nothing_and_unpickles_nothing(tmp_path):
    temp, cache = tmp_path / "temp", tmp_path / "cache"
    temp.mkdir()
    marker = tmp_path / "marker"
    folder = cache / "april-lang"
    folder.mkdir(parents=True)
    os.chmod(folder, 0o700)
    v = sys.version_info
    for name in (f"modula2-lark{lark.__version__}-py{v[0]}{v[1]}.cache", "tables.pickle"):  # an older cache
        (folder / name).write_bytes(b"0\n" + pickle.dumps(Planted(marker)))
    env = dict(os.environ, XDG_CACHE_HOME=str(cache), TMPDIR=str(temp))
    r = subprocess.run(
        [sys.executable, "-m", "april_lang", "check", str(HELLO)], env=env, capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    assert not marker.exists()
    assert list(temp.iterdir()) == []
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        [f"modula2-lark{lark.__version__}-py{v[0]}{v[1]}.cache", "tables.pickle"]
    )


@pytest.mark.parametrize("text", ["MODULE m; BEGIN END m.", "MODULE m; BEGIN x := END m."])
def test_parse_needs_no_lark(text, tmp_path):
    """The parser's modules import nothing of lark (a process start does not pay for it)."""
    code = (
        "import sys\nfrom april_lang.parser import parse_module\n"
        "from april_lang.errors import CompileErrors\n"
        f"try:\n    parse_module({text!r})\nexcept CompileErrors:\n    pass\n"
        "print(sorted(m for m in sys.modules if m == 'lark' or m.startswith('lark.')))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


class Recorder:
    """A builder whose every method returns its name and arguments."""

    def __getattr__(self, name):
        return lambda *args: (name, args)


def test_the_parse_loops_reductions_build_what_the_rules_say():
    """lalr.step_builder (the parse loop's reductions) gives what lalr.rule_builder gives, for
    every rule; None (the state changes, the value stays) only where that is the one child."""
    for rule in tables.RULES:
        _origin, size, _name, _expand1, include, _nones = rule
        spliced = {index for index, splice, _ in include or () if splice}
        children = [[f"s{i}a", f"s{i}b"] if i in spliced else f"c{i}" for i in range(size)]
        expected = lalr.rule_builder(rule, Recorder())(list(children))
        step = lalr.step_builder(rule, Recorder())
        if step is None:
            assert size == 1 and expected == children[0], rule
        else:
            assert step(list(children)) == expected, rule


def test_a_repetition_extends_its_list_in_place():
    """`_x: _x ";" item` (lark's expansion of `(";" item)*`) appends to the list its first child
    is, rather than copying it: a copy per item made a body of n statements cost n² (the list is
    the repetition's own, made by its previous reduction)."""
    repeats = ((0, True, 0), (2, True, 0))  # the list so far, ";" dropped, the item's (spliced)
    (rule,) = [r for r in tables.RULES if r[0].startswith("__stmt_seq_star") and r[4] == repeats]
    made, statement = ["s1", "s2"], ["s3"]
    assert lalr.step_builder(rule, Recorder())([made, ";", statement]) is made
    assert made == ["s1", "s2", "s3"]
