"""Every example of docs/tutorial.md and docs/repl.md runs as written and prints what the page shows.

Blocks: ```modula2 that starts with MODULE is a program, saved as <module name, lower case>.april;
```sh holds `$ april ...` commands, each followed by the output it prints; ```april-repl is a
session, lines after "april> " or "  ...> " typed, the other lines what it prints. All run in one
scratch directory that has the repository's programs/ in it, two at a time."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = ("docs/tutorial.md", "docs/repl.md")
FENCE = re.compile(r"^```([\w-]+)\n(.*?)^```$", re.M | re.S)
PROMPTS = ("april> ", "  ...> ")


@dataclass
class Example:
    page: str
    line: int
    kind: str  # "command" or "session"
    typed: str  # the command line, or the session's input
    expected: str  # what it prints on standard output

    @property
    def id(self) -> str:
        return f"{Path(self.page).stem}:{self.line}"


def blocks(page: str) -> list[tuple[int, str, str]]:
    text = (ROOT / page).read_text(encoding="utf-8")
    return [(text[: m.start()].count("\n") + 1, m.group(1), m.group(2)) for m in FENCE.finditer(text)]


def programs(page: str) -> dict[str, str]:
    """The page's MODULE blocks by file name."""
    found = {}
    for _line, lang, body in blocks(page):
        m = re.match(r"MODULE (\w+);", body)
        if lang == "modula2" and m:
            found[m.group(1).lower() + ".april"] = body
    return found


def examples(page: str) -> list[Example]:
    found = []
    for line, lang, body in blocks(page):
        if lang == "sh":
            for k, chunk in enumerate(re.split(r"^(?=\$ )", body, flags=re.M)):
                if chunk.strip():
                    command, _, output = chunk.partition("\n")
                    found.append(Example(page, line + k, "command", command[2:], output))
        elif lang == "april-repl":
            lines = body.splitlines(keepends=True)
            typed = "".join(x[len(PROMPTS[0]) :] for x in lines if x.startswith(PROMPTS))
            output = "".join(x for x in lines if not x.startswith(PROMPTS))
            found.append(Example(page, line, "session", typed, output))
    return found


ALL = [e for page in PAGES for e in examples(page)]


def run(example: Example, where: Path) -> subprocess.CompletedProcess[str]:
    """A command runs in the shell as typed, with `april` on the PATH; a session is fed to `april repl`."""
    if example.kind == "command":
        args, stdin = ["/bin/sh", "-c", example.typed], ""
    else:
        args, stdin = [str(where / "bin" / "april"), "repl"], example.typed
    env = {"HOME": str(where), "PATH": f"{where / 'bin'}:/usr/bin:/bin"}
    # A session's page shows its errors where they appear: read them from the same pipe.
    stderr = subprocess.STDOUT if example.kind == "session" else subprocess.PIPE
    return subprocess.run(
        args, input=stdin, stdout=subprocess.PIPE, stderr=stderr, text=True, cwd=where, env=env, timeout=600
    )


def prepare_workdir(where: Path) -> None:
    """A directory where the pages' commands run as typed: programs/, an `april` on PATH and
    every program the pages write out."""
    (where / "programs").symlink_to(ROOT / "programs")
    (where / "bin").mkdir()
    shim = where / "bin" / "april"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m april_lang "$@"\n')
    shim.chmod(0o755)
    for page in PAGES:
        for name, source in programs(page).items():
            (where / name).write_text(source, encoding="utf-8")


@pytest.fixture(scope="module")
def results(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[Path, dict[str, subprocess.CompletedProcess[str]]]:
    where = tmp_path_factory.mktemp("tutorial")
    prepare_workdir(where)
    with ThreadPoolExecutor(max_workers=2) as pool:
        done = dict(zip([e.id for e in ALL], pool.map(lambda e: run(e, where), ALL), strict=True))
    return where, done


def test_the_pages_have_examples_of_each_kind() -> None:
    kinds = {(Path(e.page).stem, e.kind) for e in ALL}
    assert {("tutorial", "command"), ("tutorial", "session"), ("repl", "session")} <= kinds
    assert "first.april" in programs("docs/tutorial.md")
    for e in ALL:  # a command runs a program of the page or of programs/
        words = shlex.split(e.typed) if e.kind == "command" else []
        if words[:2] == ["april", "run"]:
            assert words[2] in programs(e.page) or (ROOT / words[2]).exists(), words[2]


@pytest.mark.parametrize("example", ALL, ids=[e.id for e in ALL])
def test_example_prints_what_the_page_shows(example: Example, results) -> None:
    where, done = results
    result = done[example.id]
    assert "Traceback" not in (result.stderr or "") + result.stdout
    if example.kind == "command":
        assert result.returncode == 0, result.stderr
        assert result.stderr == ""
    assert result.stdout == example.expected
    for png in re.findall(r"(?:--plot |:plot )(\S+)", example.typed):
        assert (where / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def update_pages() -> None:
    """Rewrite the output shown under each `$ april ...` command of the pages with what it prints
    now (after a change of the simulator or of programs/): python tests/test_tutorial.py --update"""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        where = Path(tmp)
        prepare_workdir(where)
        for page in PAGES:

            def fresh(m: re.Match[str]) -> str:
                if m.group(1) != "sh":
                    return m.group(0)
                body = ""
                for chunk in re.split(r"^(?=\$ )", m.group(2), flags=re.M):
                    if chunk.strip():
                        command = chunk.partition("\n")[0]
                        result = run(Example("", 0, "command", command[2:], ""), where)
                        body += command + "\n" + result.stdout
                return f"```sh\n{body}```"

            path = ROOT / page
            path.write_text(FENCE.sub(fresh, path.read_text(encoding="utf-8")), encoding="utf-8")


if __name__ == "__main__" and sys.argv[1:] == ["--update"]:
    update_pages()
