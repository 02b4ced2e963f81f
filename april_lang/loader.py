"""Where the modules a program imports are found (the search path of docs/language.md).

A user module Name is a definition module in Name.def and an implementation module in
Name.mod (or Name.april). Both are looked for, in this order,

  1. in the folder of the importing program (the REPL: the current folder),
  2. in each folder given with -I DIR, in order,
  3. in each folder of the APRIL_PATH environment variable (separated like PATH),

and a name found in none of them is one of the built-in modules (InOut, Robot, ...), if
there is one of that name. The implementation is looked for first beside its definition.
"""

from __future__ import annotations

import os

from april_lang.record import record

IMPLEMENTATION_SUFFIXES = (".mod", ".april")


@record
class SourceFile:
    path: str  # as it is shown in messages: relative when the folder was given relative
    text: str


class ModuleLoader:
    def __init__(self, folders: list[str]):
        self.folders = folders
        self.read_files: dict[str, SourceFile] = {}  # every file read, by path
        # every search made and what it found: ("def", name, "", path) or ("mod", name, definition,
        # path); with read_files, what a compile depended on (the program cache compares them)
        self.lookups: list[tuple[str, str, str, str | None]] = []

    def find_definition(self, name: str) -> str | None:
        found = first_file([os.path.join(folder, f"{name}.def") for folder in self.folders])
        self.lookups.append(("def", name, "", found))
        return found

    def find_implementation(self, name: str, definition: str) -> str | None:
        folders = dict.fromkeys([os.path.dirname(definition) or ".", *self.folders])
        paths = [
            os.path.join(folder, f"{name}{suffix}")
            for folder in folders
            for suffix in IMPLEMENTATION_SUFFIXES
        ]
        found = first_file(paths)
        self.lookups.append(("mod", name, definition, found))
        return found

    def read(self, path: str) -> SourceFile | str:
        """The file, or the reason it cannot be read."""
        if path in self.read_files:
            return self.read_files[path]
        try:
            with open(path, encoding="utf-8") as f:  # (not pathlib: 5 ms of imports at every start)
                text = f.read()
        except (OSError, UnicodeDecodeError) as e:
            return f"cannot read {path}: {e}"
        self.read_files[path] = SourceFile(path, text)
        return self.read_files[path]


def first_file(paths: list[str]) -> str | None:
    for path in paths:
        if os.path.isfile(path):
            return tidy(path)
    return None


def tidy(path: str) -> str:
    """'./A.def' -> 'A.def': the file name as a user would write it."""
    return os.path.normpath(path)


def search_folders(program: str | None, includes: list[str] | None = None) -> list[str]:
    """The folders searched for user modules, for a program file (None: the current folder)."""
    first = os.path.dirname(program) if program and not program.startswith("<") else ""
    folders = [first or ".", *(includes or [])]
    folders += [f for f in os.environ.get("APRIL_PATH", "").split(os.pathsep) if f]
    return list(dict.fromkeys(folders))
