"""The REPL's line editor at a terminal: prompt_toolkit, with the APRIL lexer and completion.

An input is edited as a whole: Enter on an input that does not parse yet (an open IF,
PROCEDURE, comment, ...) starts a new line under the continuation prompt, keeping the
indentation; Enter on a complete input (april_lang.repl.is_complete), an empty line or
a ':' command hands it to the session. Meta-Enter (Esc then Enter) hands it over as it is.
The input is highlighted with april_lang.highlight's lexer as it is typed; Tab (and typing
after a '.') completes names from april_lang.completion, the engine of the language server,
given the session's scope: what the session has imported and declared so far. The
history (Up/Down, Ctrl-R to search it) is kept in PROMPT_HISTORY_FILE, the newest
HISTORY_LENGTH inputs.

april_lang/repl.py uses this only when standard input is a terminal that can show it (not
TERM=dumb, as under Emacs' shell); elsewhere it reads lines as before.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import Any

from prompt_toolkit import PromptSession
from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document
from prompt_toolkit.history import FileHistory, History
from prompt_toolkit.key_binding import KeyBindings, KeyPressEvent
from prompt_toolkit.lexers import PygmentsLexer

from april_lang.completion import complete, importable_modules
from april_lang.highlight import AprilLexer
from april_lang.symbols import Scope

# prompt_toolkit keeps its history in its own format (entries of several lines), so not in
# readline's ~/.april_history, which the plain line reader goes on using.
PROMPT_HISTORY_FILE = "~/.april_prompt_history"
HISTORY_LENGTH = 1000  # inputs kept


class BoundedFileHistory(FileHistory):
    """prompt_toolkit's FileHistory, which only ever appends, keeping the newest `length`
    inputs: the file is rewritten with those once it holds twice as many."""

    def __init__(self, filename: str, length: int = HISTORY_LENGTH):
        super().__init__(filename)
        self.length = length

    def load_history_strings(self) -> Iterable[str]:
        newest_first = list(super().load_history_strings())
        if len(newest_first) > 2 * self.length:
            with open(self.filename, "w", encoding="utf-8"):
                pass
            for text in reversed(newest_first[: self.length]):
                self.store_string(text)
        return newest_first[: self.length]


class AprilCompleter(Completer):
    """Completion of the input being typed, from the scope the session has built up (and
    the user modules its checker can find, when given the checker)."""

    def __init__(self, scope_of: Callable[[], Scope | None], checker_of: Callable[[], Any] | None = None):
        self.scope_of = scope_of
        self.checker_of = checker_of

    def get_completions(self, document: Document, complete_event: CompleteEvent) -> Iterable[Completion]:
        text, offset = document.text, document.cursor_position
        checker = self.checker_of() if self.checker_of is not None else None
        modules = importable_modules(checker) if checker is not None else None
        found = complete(text, offset, self.scope_of(), user_modules=modules)
        after_dot = text[:offset].rstrip().endswith(".")
        if found.start == offset and not after_dot and not complete_event.completion_requested:
            return  # nothing typed yet: no menu until Tab asks for one
        for c in found.candidates:
            yield Completion(c.name, start_position=found.start - offset, display_meta=c.detail)


def usable() -> bool:
    """Whether the terminal can show prompt_toolkit's editor (a dumb one gets plain lines)."""
    from prompt_toolkit.utils import is_dumb_terminal

    return not is_dumb_terminal()


class PromptReader:
    """Reads one whole input at a time, for april_lang.repl.Repl.read_line."""

    def __init__(
        self,
        scope_of: Callable[[], Scope | None],
        continuation: str,
        history: History | None = None,
        input: Any = None,  # noqa: A002 -- prompt_toolkit's own name; tests pass a pipe input
        output: Any = None,
        checker_of: Callable[[], Any] | None = None,
    ):
        if history is None:
            history = BoundedFileHistory(os.path.expanduser(PROMPT_HISTORY_FILE))
        self.session: PromptSession[str] = PromptSession(
            multiline=True,
            key_bindings=enter_bindings(),
            prompt_continuation=lambda _width, _line, _wrap: continuation,
            lexer=PygmentsLexer(AprilLexer),
            completer=AprilCompleter(scope_of, checker_of),
            complete_while_typing=True,
            history=history,
            input=input,
            output=output,
        )

    def read(self, prompt: str) -> str | None:
        """An input, ending in a newline; None at end of input (Ctrl-D on an empty line).
        Ctrl-C raises KeyboardInterrupt, as input() does."""
        try:
            return self.session.prompt(prompt) + "\n"
        except EOFError:
            return None


def enter_bindings() -> KeyBindings:
    from april_lang.repl import EditedInput

    bindings = KeyBindings()
    edited = EditedInput()  # the buffer's account from one Enter to the next: no parse per line

    @bindings.add("enter")
    def _enter(event: KeyPressEvent) -> None:
        buffer = event.current_buffer
        buffer.complete_state = None  # a name picked from the menu is in the text already
        text = buffer.text
        if not text.strip() or text.lstrip().startswith(":") or edited.complete(text + "\n"):
            buffer.validate_and_handle()
        else:
            buffer.newline(copy_margin=True)

    return bindings
