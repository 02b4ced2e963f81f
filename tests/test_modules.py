"""Separate modules (definition and implementation modules in their own files) and local modules.

The multi-module conformance programs live in tests/conformance/modules/NAME/: the program module
NAME.mod beside the modules it imports, and NAME.expected, the output of the same program compiled
by gm2 (each implementation module with -c, linked with the program; tests/conformance/regen.sh).
"""

from __future__ import annotations

import io
import json
import os
from pathlib import Path

import pytest

from april_lang import cli
from april_lang.driver import compile_source, run_source
from tests.conformance.runner import check_april, read_optional, run_april
from tests.test_errors import FIRST_LINE, check_excerpt, fragment_found

HERE = Path(__file__).resolve().parent / "conformance" / "modules"
CASES = sorted(p for p in HERE.iterdir() if p.is_dir())


def program_of(case: Path) -> Path:
    return case / f"{case.name}.mod"


def test_suite_is_complete():
    assert len(CASES) >= 12
    missing = [c.name for c in CASES if not (c / f"{c.name}.expected").exists()]
    assert not missing, f"no golden output for {missing}: run tests/conformance/regen.sh"


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_program_output_matches_gm2(case: Path):
    expected = (case / f"{case.name}.expected").read_text()
    outcome = run_april(program_of(case), stdin=read_optional(case / f"{case.name}.stdin"))
    assert outcome.stderr == "", outcome.stderr
    assert outcome.stdout == expected
    assert outcome.status == 0


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_check_accepts_program_and_definitions(case: Path):
    outcome = check_april(program_of(case))
    assert (outcome.status, outcome.stderr) == (0, ""), outcome.stderr
    for module in sorted(case.glob("*.def")) + [m for m in case.glob("*.mod") if m != program_of(case)]:
        outcome = check_april(module)  # a definition alone; an implementation against its definition
        assert (outcome.status, outcome.stderr) == (0, ""), outcome.stderr


def write(folder: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (folder / name).write_text(text)


GREETER = {
    "Greeter.def": "DEFINITION MODULE Greeter;\nPROCEDURE Hello;\nEND Greeter.\n",
    "Greeter.mod": (
        "IMPLEMENTATION MODULE Greeter;\nFROM InOut IMPORT WriteString, WriteLn;\n"
        'PROCEDURE Hello;\nBEGIN WriteString("hello"); WriteLn END Hello;\n'
        'BEGIN WriteString("Greeter body"); WriteLn\nEND Greeter.\n'
    ),
}
USES_GREETER = "MODULE Main;\nIMPORT Greeter;\nBEGIN Greeter.Hello; Greeter.Hello\nEND Main.\n"


def test_search_path_order(tmp_path, monkeypatch):
    """Beside the program first, then -I folders in order, then APRIL_PATH."""
    (tmp_path / "prog").mkdir()
    for folder, word in (("inc", "from -I"), ("env", "from APRIL_PATH"), ("prog", "beside")):
        (tmp_path / folder).mkdir(exist_ok=True)
        files = {k: v.replace('"hello"', f'"{word}"') for k, v in GREETER.items()}
        write(tmp_path / folder, files)
    main = tmp_path / "prog" / "Main.mod"
    main.write_text(USES_GREETER)
    monkeypatch.setenv("APRIL_PATH", str(tmp_path / "env"))
    run = run_source(main.read_text(), str(main), includes=[str(tmp_path / "inc")])
    assert run.stdout == "Greeter body\nbeside\nbeside\n"
    for name in GREETER:
        (tmp_path / "prog" / name).unlink()
    run = run_source(main.read_text(), str(main), includes=[str(tmp_path / "inc")])
    assert run.stdout == "Greeter body\nfrom -I\nfrom -I\n"
    run = run_source(main.read_text(), str(main))
    assert run.stdout == "Greeter body\nfrom APRIL_PATH\nfrom APRIL_PATH\n"
    monkeypatch.delenv("APRIL_PATH")
    run = run_source(main.read_text(), str(main))
    assert run.status == 1 and "unknown module Greeter" in run.stderr


def test_cli_include_option(tmp_path):
    (tmp_path / "lib").mkdir()
    write(tmp_path / "lib", GREETER)
    main = tmp_path / "Main.mod"
    main.write_text(USES_GREETER)
    out, err = io.StringIO(), io.StringIO()
    assert cli.main(["run", "-I", str(tmp_path / "lib"), str(main)], out=out, err=err) == 0, err.getvalue()
    assert out.getvalue() == "Greeter body\nhello\nhello\n"
    out, err = io.StringIO(), io.StringIO()
    assert cli.main(["check", str(main), "-I", str(tmp_path / "lib")], out=out, err=err) == 0
    assert cli.main(["check", str(main)], out=out, err=err) == 1
    assert "unknown module Greeter" in err.getvalue()


def test_a_module_imported_twice_is_compiled_once(tmp_path):
    """Two importers of Greeter: one copy of its code, and its body runs once."""
    write(tmp_path, GREETER)
    write(
        tmp_path,
        {
            "Polite.def": "DEFINITION MODULE Polite;\nPROCEDURE Greet;\nEND Polite.\n",
            "Polite.mod": (
                "IMPLEMENTATION MODULE Polite;\nIMPORT Greeter;\n"
                "PROCEDURE Greet;\nBEGIN Greeter.Hello END Greet;\nEND Polite.\n"
            ),
        },
    )
    main = tmp_path / "Main.mod"
    main.write_text("MODULE Main;\nIMPORT Greeter, Polite;\nBEGIN Polite.Greet; Greeter.Hello\nEND Main.\n")
    prog = compile_source(main.read_text(), str(main))
    names = [code.name for code in prog.codes]
    assert names.count("Greeter.Hello") == 1 and names.count("Greeter") == 1
    assert run_source(main.read_text(), str(main)).stdout == "Greeter body\nhello\nhello\n"


def test_disasm_shows_every_module(tmp_path):
    write(tmp_path, GREETER)
    main = tmp_path / "Main.mod"
    main.write_text(USES_GREETER)
    out, err = io.StringIO(), io.StringIO()
    assert cli.main(["disasm", str(main)], out=out, err=err) == 0
    text = out.getvalue()
    assert "== module body Main" in text
    assert f"== procedure Greeter.Hello (code 1, level 1, 0 slots, {tmp_path / 'Greeter.mod'})" in text
    assert "== module body Greeter" in text
    assert 'BEGIN WriteString("hello"); WriteLn END Hello;' in text  # the module's own source lines


def test_runtime_error_in_a_module_names_its_file(tmp_path):
    write(
        tmp_path,
        {
            "Div.def": "DEFINITION MODULE Div;\nPROCEDURE Q(a, b: INTEGER): INTEGER;\nEND Div.\n",
            "Div.mod": (
                "IMPLEMENTATION MODULE Div;\nPROCEDURE Q(a, b: INTEGER): INTEGER;\n"
                "BEGIN\n  RETURN a DIV b\nEND Q;\nEND Div.\n"
            ),
        },
    )
    main = tmp_path / "Main.mod"
    main.write_text("MODULE Main;\nIMPORT Div, InOut;\nBEGIN\n  InOut.WriteInt(Div.Q(1, 0), 3)\nEND Main.\n")
    run = run_source(main.read_text(), str(main))
    lines = run.stderr.splitlines()
    assert run.status == 3
    assert lines[0] == f"{tmp_path / 'Div.mod'}:4:10: runtime error: division by zero", lines
    assert lines[1].strip() == "RETURN a DIV b"
    assert lines[3].strip() == f"in Div.Q at {tmp_path / 'Div.mod'}:4:10"
    assert lines[4].strip() == f"in Main (module body) at {main}:4:18"


def test_a_runtime_warning_in_a_module_names_its_file(tmp_path):
    """The same call in the program and in a module, at the same line and column of each: each
    warns once (a warning is once per call site), at its own file."""
    write(
        tmp_path,
        {
            "Slow.def": "DEFINITION MODULE Slow;\nPROCEDURE Set;\nEND Slow.\n",
            "Slow.mod": (
                "IMPLEMENTATION MODULE Slow;\nFROM Robot IMPORT Speed;\nPROCEDURE Set;\n"
                "BEGIN\n  Speed(0.05)\nEND Set;\nEND Slow.\n"
            ),
        },
    )
    main = tmp_path / "Main.mod"
    main.write_text(
        "MODULE Main;\nFROM Robot IMPORT Speed;\nIMPORT Slow;\n"
        "BEGIN\n  Speed(0.05); Slow.Set; Slow.Set\nEND Main.\n"
    )
    run = run_source(main.read_text(), str(main))
    assert run.status == 0, run.stderr
    lines = [line.split(": warning: ")[0] for line in run.stderr.splitlines()]
    assert lines == [f"{main}:5:3", f"{tmp_path / 'Slow.mod'}:5:3"]  # (both at line 5, column 3)


def test_opaque_type_stays_opaque_to_clients(tmp_path):
    """Inside the implementation the opaque type is its pointer type; outside it has no fields."""
    case = HERE / "opaque"
    for f in case.glob("Stacks.*"):
        (tmp_path / f.name).write_text(f.read_text())
    main = tmp_path / "Main.mod"
    main.write_text(
        "MODULE Main;\nIMPORT Stacks;\nVAR s: Stacks.Stack;\n"
        "BEGIN\n  s := Stacks.New(); s^.top := 0\nEND Main.\n"
    )
    run = run_source(main.read_text(), str(main))
    assert run.status == 1
    assert run.stderr.startswith(f"{main}:5:22: error: ^ applied to a value of type Stack, not a pointer")


def test_check_a_definition_module(tmp_path):
    write(tmp_path, {"Bad.def": "DEFINITION MODULE Bad;\nPROCEDURE P(x: Nothing);\nEND Bad.\n"})
    out, err = io.StringIO(), io.StringIO()
    assert cli.main(["check", str(tmp_path / "Bad.def")], out=out, err=err) == 1
    assert err.getvalue().startswith(f"{tmp_path / 'Bad.def'}:2:16: error: undeclared type Nothing")


def test_check_an_implementation_module_against_its_definition(tmp_path):
    case = ERRORS / "heading_var"
    outcome = check_april(case / "Lists.mod")
    assert outcome.status == 1
    assert outcome.stderr.startswith(f"{case / 'Lists.mod'}:14:18: error: parameter 1 (l) of Insert is a VAR")
    write(tmp_path, {"Zed.mod": "IMPLEMENTATION MODULE Zed;\nEND Zed.\n"})
    outcome = check_april(tmp_path / "Zed.mod")
    assert outcome.stderr.startswith(f"{tmp_path / 'Zed.mod'}:1:23: error: no definition module Zed.def")


def test_relative_paths_are_shown_as_given(tmp_path):
    write(tmp_path, GREETER)
    (tmp_path / "Main.mod").write_text(
        "MODULE Main;\nFROM Greeter IMPORT Hello, Goodbye;\nBEGIN Hello\nEND Main.\n"
    )
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        out, err = io.StringIO(), io.StringIO()
        assert cli.main(["run", "Main.mod"], out=out, err=err) == 1
    finally:
        os.chdir(cwd)
    assert err.getvalue().startswith("Main.mod:2:28: error: module Greeter does not export Goodbye")


# ---------------------------------------------------------------- errors across modules

ERRORS = Path(__file__).resolve().parent / "errors" / "modules"
ERROR_CASES = sorted(p for p in ERRORS.iterdir() if p.is_dir())


def test_every_module_error_has_an_expectation():
    assert len(ERROR_CASES) >= 15
    missing = [c.name for c in ERROR_CASES if not (c / f"{c.name}.expect.json").exists()]
    assert not missing, f"no expectation for {missing}: run tests/errors/regen_modules.py"


@pytest.mark.parametrize("case", ERROR_CASES, ids=lambda c: c.name)
@pytest.mark.parametrize("command", ["run", "check"])
def test_module_error(case: Path, command: str):
    """The first message names the file the fault is in (gm2's line there), shows its line with a
    caret under the column, and the exit status is 1; `april check` says the same."""
    expect = json.loads((case / f"{case.name}.expect.json").read_text())
    program = program_of(case)
    outcome = (run_april if command == "run" else check_april)(program)
    assert "Traceback" not in outcome.stderr
    lines = outcome.stderr.splitlines()
    assert lines, f"no diagnostic (status {outcome.status})"
    first = FIRST_LINE.match(lines[0])
    assert first, lines[0]
    assert Path(first["file"]).name == expect["file"], lines[0]
    # `april run` runs from the program's folder, `april check` is given the program's path.
    assert (case / first["file"]).resolve() == (case / expect["file"]).resolve(), lines[0]
    assert int(first["line"]) == expect["line"], f"gm2 says {expect['file']}:{expect['line']}: {lines[0]}"
    assert fragment_found(expect["fragment"], first["msg"]), f"{expect['fragment']!r} not in {lines[0]!r}"
    source_line = (case / expect["file"]).read_text().splitlines()[expect["line"] - 1]
    check_excerpt(lines, source_line, int(first["col"]))
    assert outcome.status == 1 and outcome.stdout == ""


# ---------------------------------------------------------------- the REPL


def repl(lines: str, *args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = cli.main(["repl", *args], out=out, err=err, stdin=io.StringIO(lines))
    return status, out.getvalue(), err.getvalue()


def test_repl_imports_user_modules_and_reset_forgets_them(tmp_path, monkeypatch):
    write(tmp_path, GREETER)
    monkeypatch.chdir(tmp_path)
    status, out, err = repl(
        "IMPORT Greeter;\nGreeter.Hello;\nFROM Greeter IMPORT Hello;\nHello\n:reset\nHello\n"
    )
    assert out == "Greeter body\nhello\nhello\n"  # the body once, at the first import
    assert "undeclared identifier Hello" in err and err.count("error") == 1


def test_repl_import_along_the_include_path(tmp_path, monkeypatch):
    (tmp_path / "lib").mkdir()
    write(tmp_path / "lib", GREETER)
    monkeypatch.chdir(tmp_path)
    status, out, err = repl("IMPORT Greeter;\nGreeter.Hello\n", "-I", "lib")
    assert (out, err) == ("Greeter body\nhello\n", "")
    status, out, err = repl("IMPORT Greeter;\n")
    assert "unknown module Greeter" in err


def test_repl_keeps_opaque_types_opaque(monkeypatch):
    monkeypatch.chdir(HERE / "opaque")
    lines = "IMPORT Stacks;\nVAR s: Stacks.Stack;\ns := Stacks.New(); Stacks.Push(s, 7)\ns^.top := 0\n"
    status, out, err = repl(lines + "FROM InOut IMPORT WriteInt;\nWriteInt(Stacks.Pop(s), 2)\n")
    assert out == " 7"
    assert err.startswith("<repl>:1:1: error: ^ applied to a value of type Stack, not a pointer")


def test_repl_reports_errors_in_the_imported_file(tmp_path, monkeypatch):
    write(tmp_path, {"Broken.def": "DEFINITION MODULE Broken;\nPROCEDURE P(x: Nothing);\nEND Broken.\n"})
    monkeypatch.chdir(tmp_path)
    status, out, err = repl("IMPORT Broken;\n")
    assert err.startswith("Broken.def:2:16: error: undeclared type Nothing\n")


# ---------------------------------------------------------------- local modules (APRIL beyond gm2)


def run_text(text: str) -> tuple[int, str, str]:
    result = run_source(text, "local.mod")
    return result.status, result.stdout, result.stderr


def test_export_qualified_names_are_reached_only_through_the_module():
    """gm2 -fpim rejects EXPORT QUALIFIED in a local module; APRIL gives it PIM's meaning."""
    program = (
        "MODULE local;\nFROM InOut IMPORT WriteInt;\n"
        "MODULE Box;\n  EXPORT QUALIFIED size, Grow;\n  VAR size: INTEGER;\n"
        "  PROCEDURE Grow; BEGIN INC(size) END Grow;\nBEGIN size := 40\nEND Box;\n"
        "BEGIN\n  Box.Grow; Box.Grow; WriteInt(Box.size, 3){}\nEND local.\n"
    )
    assert run_text(program.format("")) == (0, " 42", "")
    status, out, err = run_text(program.format("; Grow"))
    assert status == 1 and err.startswith("local.mod:10:46: error: undeclared identifier Grow")


def test_return_in_a_local_module_body_is_an_error():
    program = "MODULE local;\nMODULE Inner;\nBEGIN\n  RETURN\nEND Inner;\nBEGIN\nEND local.\n"
    status, out, err = run_text(program)
    assert status == 1
    assert err.startswith("local.mod:4:3: error: RETURN in the body of local module Inner is not supported")


def test_a_local_module_imports_a_procedure_declared_before_it():
    program = (
        "MODULE local;\nFROM InOut IMPORT WriteString, WriteLn;\n"
        "PROCEDURE Say(s: ARRAY OF CHAR); BEGIN WriteString(s); WriteLn END Say;\n"
        'MODULE Inner;\n  IMPORT Say;\nBEGIN\n  Say("inner")\nEND Inner;\n'
        'BEGIN\n  Say("outer")\nEND local.\n'
    )
    assert run_text(program) == (0, "inner\nouter\n", "")


def test_local_module_variables_in_a_procedure_are_fresh_at_each_call():
    program = (
        "MODULE local;\nFROM InOut IMPORT WriteInt;\n"
        "PROCEDURE P;\n  MODULE Count;\n    IMPORT WriteInt;\n    EXPORT Up;\n    VAR n: INTEGER;\n"
        "    PROCEDURE Up; BEGIN INC(n); WriteInt(n, 3) END Up;\n  BEGIN n := 10\n  END Count;\n"
        "BEGIN Up; Up\nEND P;\nBEGIN P; P\nEND local.\n"
    )
    assert run_text(program) == (0, " 11 12 11 12", "")


def test_repl_load_finds_the_modules_beside_the_program(tmp_path, monkeypatch):
    (tmp_path / "elsewhere").mkdir()
    write(tmp_path / "elsewhere", GREETER)
    (tmp_path / "elsewhere" / "Main.mod").write_text(USES_GREETER)
    monkeypatch.chdir(tmp_path)
    status, out, err = repl(":load elsewhere/Main.mod\n")
    assert (out, err) == ("Greeter body\nhello\nhello\n", "")
