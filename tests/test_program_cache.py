"""`april run`'s compiled-program cache (april_lang/program_cache.py): a second run of a program takes
its compile from the cache, with the same output, warnings, errors and exit status as the first; any
change to what the compile read (the program, a module it imports, which file a search finds, the
options that change the translation) makes it compile again; compile errors are never stored; a
cache that cannot be written, or APRIL_NO_CACHE=1, changes nothing but the time.

tests/conftest.py points the cache at a folder of the session's; each test here at its own."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

from april_lang.cli import main

ROOT = Path(__file__).resolve().parents[1]

GREET_DEF = """DEFINITION MODULE Greet;
  PROCEDURE Hello;
  PROCEDURE Fail(n: INTEGER);
END Greet.
"""

GREET_MOD = """IMPLEMENTATION MODULE Greet;
  FROM InOut IMPORT WriteString, WriteLn;
  VAR a: ARRAY [0..3] OF INTEGER;
  PROCEDURE Hello;
  BEGIN WriteString("{text}"); WriteLn
  END Hello;
  PROCEDURE Fail(n: INTEGER);
  BEGIN a[n] := 1
  END Fail;
END Greet.
"""

MAIN = """MODULE Main;
  FROM InOut IMPORT WriteString, WriteInt, WriteLn;
  IMPORT Greet;
  VAR i: INTEGER;
BEGIN
  Greet.Hello;
  FOR i := 1 TO 3 DO WriteInt(i * i, 3) END; WriteLn;
  {tail}
END Main.
"""


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("APRIL_CACHE_DIR", str(folder))
    monkeypatch.delenv("APRIL_NO_CACHE", raising=False)
    return folder


def write_program(where: Path, text: str = "Hello", tail: str = "") -> Path:
    (where / "Greet.def").write_text(GREET_DEF)
    (where / "Greet.mod").write_text(GREET_MOD.replace("{text}", text))
    program = where / "main.april"
    program.write_text(MAIN.replace("{tail}", tail))
    return program


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(["run", *argv], out, err, io.StringIO())
    return status, out.getvalue(), err.getvalue()


def entries(cache: Path) -> list[Path]:
    return sorted(cache.glob("*.run")) if cache.exists() else []


WARNED = """MODULE Warned;
  FROM InOut IMPORT WriteString, WriteLn;
  FROM Robot IMPORT Und;
  VAR r: REAL;
BEGIN
  r := 1.0;
  IF r = Und THEN WriteString("never") END;
  WriteString("done"); WriteLn
END Warned.
"""


def test_a_second_run_is_taken_from_the_cache_and_gives_the_same(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path)
    first = run(str(program))
    assert first == (0, "Hello\n  1  4  9\n", "")
    [entry] = entries(cache)
    made = entry.stat().st_mtime_ns
    assert run(str(program)) == first
    assert entry.stat().st_mtime_ns == made  # read, not written again


def test_warnings_are_printed_by_a_cached_run_too(cache: Path, tmp_path: Path) -> None:
    program = tmp_path / "warned.april"
    program.write_text(WARNED)
    first = run(str(program))
    assert first[0] == 0 and first[1] == "done\n"
    assert "warning: r = Und is always FALSE" in first[2] and "IF r = Und" in first[2]  # with its excerpt
    assert len(entries(cache)) == 1
    assert run(str(program)) == first


def test_a_cached_run_does_not_import_the_front_end(cache: Path, tmp_path: Path) -> None:
    """The point of the cache: the parser, checker, compiler and translator stay unimported."""
    program = write_program(tmp_path)
    script = (
        "import sys\nfrom april_lang.cli import main\nstatus = main(['run', sys.argv[1]])\n"
        "front = ('april_lang.parser', 'april_lang.checker', 'april_lang.compiler', 'april_lang.ast',"
        " 'april_lang.vm.translator')\n"
        "print(status, [m for m in front if m in sys.modules])\n"
    )
    env = {**os.environ, "APRIL_CACHE_DIR": str(cache)}
    runs = [
        subprocess.run([sys.executable, "-c", script, str(program)], capture_output=True, text=True, env=env)
        for _ in range(2)
    ]
    assert runs[0].stdout.splitlines()[-1].startswith("0 ['april_lang.parser'")
    assert runs[1].stdout.splitlines()[-1] == "0 []"
    assert runs[0].stdout == runs[1].stdout.replace("0 []", runs[0].stdout.splitlines()[-1])
    assert runs[0].stderr == runs[1].stderr


def test_editing_an_imported_module_is_seen(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path, "Hello")
    assert run(str(program))[1].startswith("Hello\n")
    (tmp_path / "Greet.mod").write_text(GREET_MOD.replace("{text}", "Changed"))
    assert run(str(program))[1].startswith("Changed\n")
    promised = GREET_DEF.replace("PROCEDURE Hello;", "PROCEDURE Hello; PROCEDURE X;")
    (tmp_path / "Greet.def").write_text(promised)
    status, _, err = run(str(program))
    assert status == 1 and "X" in err  # the interface now promises a procedure the module lacks


def test_editing_the_program_is_seen(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path)
    run(str(program))
    program.write_text(MAIN.replace("{tail}", 'WriteString("more")'))
    assert run(str(program))[1].endswith("more")
    assert len(entries(cache)) == 1  # the program's entry, replaced


def test_a_module_put_where_an_earlier_folder_finds_it_is_seen(cache: Path, tmp_path: Path) -> None:
    """The program finds Greet through -I; a Greet beside the program comes first from then on."""
    lib = tmp_path / "lib"
    lib.mkdir()
    write_program(lib, "from lib")
    here = tmp_path / "here"
    here.mkdir()
    program = here / "main.april"
    program.write_text(MAIN.replace("{tail}", ""))
    assert run(str(program), "-I", str(lib))[1].startswith("from lib\n")
    write_program(here, "from beside")
    program.write_text(MAIN.replace("{tail}", ""))
    assert run(str(program), "-I", str(lib))[1].startswith("from beside\n")


def test_a_runtime_error_in_an_imported_module_reads_the_same(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path, tail="Greet.Fail(7)")
    first = run(str(program))
    assert first[0] == 3 and "Greet.mod:8:" in first[2] and "index" in first[2]
    assert run(str(program)) == first


def test_compile_errors_are_not_stored(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path, tail="i := TRUE")
    first = run(str(program))
    assert first[0] == 1 and "error" in first[2]
    assert entries(cache) == []
    assert run(str(program)) == first


def test_max_instructions_has_an_entry_of_its_own(cache: Path, tmp_path: Path) -> None:
    """The translation counts instructions only when --max-instructions is given."""
    program = write_program(tmp_path, tail="LOOP END")
    for _ in range(2):
        status, out, err = run(str(program), "--max-instructions", "1000")
        assert status == 3 and "--max-instructions limit of 1000" in err
    program.write_text(MAIN.replace("{tail}", ""))
    assert run(str(program))[0] == 0
    assert run(str(program), "--max-instructions", "1000")[0] == 0
    assert len(entries(cache)) == 2


def test_a_cache_that_cannot_be_written_is_skipped(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("APRIL_CACHE_DIR", str(blocker / "cache"))  # a folder inside a file: no
    program = write_program(tmp_path)
    first = run(str(program))
    assert first[0] == 0 and first[1].startswith("Hello\n")
    assert run(str(program)) == first


def test_april_no_cache_turns_it_off(cache: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("APRIL_NO_CACHE", "1")
    program = write_program(tmp_path)
    assert run(str(program))[0] == 0
    assert entries(cache) == []


def test_the_folder_is_the_users_cache_unless_told(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from april_lang import program_cache

    monkeypatch.delenv("APRIL_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert program_cache.folder() == str(tmp_path / "xdg" / "april")
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert program_cache.folder() == str(tmp_path / "home" / ".cache" / "april")
    monkeypatch.setenv("HOME", "")  # no home: no cache (not a folder named ~ where the run is)
    monkeypatch.setattr(os.path, "expanduser", lambda path: path)
    assert program_cache.folder() is None
    monkeypatch.setenv("APRIL_CACHE_DIR", str(tmp_path / "told"))
    assert program_cache.folder() == str(tmp_path / "told")


def test_a_damaged_entry_is_compiled_again(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path)
    first = run(str(program))
    [entry] = entries(cache)
    entry.write_bytes(entry.read_bytes()[:100])
    assert run(str(program)) == first
    entry.write_bytes(b"not an entry")
    assert run(str(program)) == first


def test_an_entry_of_another_interpreter_is_not_read(cache: Path, tmp_path: Path) -> None:
    """Code objects are the interpreter's own: an entry whose first line names another is skipped
    before a byte of its code is read."""
    program = write_program(tmp_path)
    first = run(str(program))
    [entry] = entries(cache)
    data = entry.read_bytes()
    line = data.index(b"\n")
    entry.write_bytes(data[:line].replace(b"3.", b"9.") + data[line:])  # the version it names
    made = entry.stat().st_mtime_ns
    assert run(str(program)) == first
    assert entry.stat().st_mtime_ns != made  # compiled and stored again, with its own first line
    assert entry.read_bytes().startswith(data[: line + 1])


@pytest.mark.skipif(not hasattr(os, "getuid") or os.getuid() != 0, reason="needs root to give a file away")
def test_an_entry_another_user_wrote_is_not_taken(cache: Path, tmp_path: Path) -> None:
    program = write_program(tmp_path)
    first = run(str(program))
    [entry] = entries(cache)
    os.chown(entry, 65534, 65534)
    assert run(str(program)) == first
    assert entry.stat().st_uid == 0  # compiled and stored again, the user's own


def test_a_changed_april_lang_file_is_seen(
    cache: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The fingerprint of the language's own files is part of what an entry was made from."""
    from april_lang import program_cache

    program = write_program(tmp_path)
    first = run(str(program))
    [entry] = entries(cache)
    made = entry.stat().st_mtime_ns
    real = program_cache.package_fingerprint
    monkeypatch.setattr(program_cache, "package_fingerprint", lambda: [*real(), ("new.py", 1, 1)])
    assert run(str(program)) == first
    assert entry.stat().st_mtime_ns != made  # compiled and stored again


NOISY = """MODULE Noisy;
  FROM InOut IMPORT WriteLn;
  FROM RealInOut IMPORT WriteReal;
  FROM Robot IMPORT AXIS;
  FROM Sensors IMPORT ReadForce, Component;
  VAR k: INTEGER;
BEGIN
  FOR k := 1 TO 3 DO WriteReal(Component(ReadForce(), Z), 14); WriteLn END
END Noisy.
"""


def test_the_same_seed_gives_the_same_output_cold_or_warm(cache: Path, tmp_path: Path) -> None:
    program = tmp_path / "noisy.april"
    program.write_text(NOISY)
    trace = tmp_path / "trace.csv"
    runs = []
    for _ in range(2):
        runs.append((run(str(program), "--seed", "7", "--trace", str(trace)), trace.read_bytes()))
    assert len(entries(cache)) == 1
    assert runs[0] == runs[1]
    assert runs[0][0][0] == 0 and len(set(runs[0][0][1].split())) > 1  # noisy readings, not one value
    other = run(str(program), "--seed", "8", "--trace", str(trace))
    assert other[1] != runs[0][0][1]


CONFORMANCE = sorted((ROOT / "tests" / "conformance").glob("*.mod"))


@pytest.mark.parametrize("path", CONFORMANCE, ids=lambda p: p.stem)
def test_a_conformance_program_prints_the_same_from_the_cache(cache: Path, path: Path) -> None:
    """Each program of tests/conformance (GNU Modula-2's outputs), compiled, then from the cache."""
    stdin = path.with_suffix(".stdin").read_text() if path.with_suffix(".stdin").exists() else ""
    expected = (0, path.with_suffix(".expected").read_text(), "")
    for _ in range(2):
        out, err = io.StringIO(), io.StringIO()
        status = main(["run", str(path)], out, err, io.StringIO(stdin))
        assert (status, out.getvalue(), err.getvalue()) == expected
    assert len(entries(cache)) == 1


def test_a_fault_in_a_later_part_of_a_long_body_reads_the_same(cache: Path, tmp_path: Path) -> None:
    """A long body is translated into several host functions (vm/structured.py, PART_LINES): from
    the cache, each part's positions and its place in the chain of calls are the same."""
    from tests.test_vm_cli import long_program

    program = tmp_path / "long.april"
    program.write_text(long_program(1500, fault_at=1400))
    first = run(str(program))
    assert first[0] == 3 and "division by zero" in first[2] and "in Long (module body)" in first[2]
    assert run(str(program)) == first
    assert len(entries(cache)) == 1
