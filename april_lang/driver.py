"""Compile and run helpers: the path from source text to a finished run, used by the CLI and tests.

    compile_source(source, filename) -> Program      raises CompileErrors
    run_program(program, ctx)                        raises AprilRuntimeError
    run_source(source, ...)                          both, for tests: returns a RunResult
"""

from __future__ import annotations

import io
import sys
from dataclasses import dataclass, field
from typing import Any, TextIO

from april_lang.checker import Checker
from april_lang.chunk import Program
from april_lang.compiler import compile_program
from april_lang.errors import (
    EXIT_COMPILE,
    EXIT_OK,
    AprilRuntimeError,
    CompileErrors,
    format_compile_error,
    format_runtime_error,
)
from april_lang.stdlib.native import NativeContext, NativeModule
from april_lang.vm import InternalError, Machine


@dataclass
class RunOptions:
    """The options of `april run` that the robot runtime reads (see cli.py)."""

    trace: str | None = None
    plot: str | None = None
    snapshot: str | None = None
    gui: bool = False
    period_ms: float = 28.0
    seed: int = 0
    max_steps: int | None = None


def parse(source: str, filename: str) -> Any:
    from april_lang.parser import parse_module

    return parse_module(source, filename)


def compile_source(source: str, filename: str = "<input>",
                   natives: dict[str, NativeModule] | None = None) -> Program:
    tree = parse(source, filename)
    info = Checker(natives).check_module(tree)
    return compile_program(tree, info, filename, source)


def check_source(source: str, filename: str = "<input>", natives: dict[str, NativeModule] | None = None) -> None:
    tree = parse(source, filename)
    Checker(natives).check_module(tree)


class Output:
    """Buffered program output: flushed when large, before input is read, before errors and at the end."""

    def __init__(self, stream: TextIO):
        self.stream = stream
        self.parts: list[str] = []
        self.size = 0

    def write(self, text: str) -> None:
        self.parts.append(text)
        self.size += 1
        if self.size >= 4096:
            self.flush()

    def flush(self) -> None:
        if self.parts:
            self.stream.write("".join(self.parts))
            self.parts.clear()
            self.size = 0
        self.stream.flush()


def make_context(out: Output, stdin: TextIO, options: RunOptions | None = None) -> NativeContext:
    options = options or RunOptions()

    def read_line() -> str | None:
        out.flush()
        line = stdin.readline()
        return line if line else None

    ctx = NativeContext(write=out.write, read_line=read_line, seed=options.seed)
    ctx.options = options  # type: ignore[attr-defined]
    ctx.make_robot = robot_factory(ctx, options)
    return ctx


def robot_factory(ctx: NativeContext, options: RunOptions) -> Any:
    """How the robot runtime is started on first use (None while the runtime offers no entry point)."""
    try:
        from april_lang.runtime import make_robot  # type: ignore[attr-defined]
    except ImportError:
        return None
    return lambda: make_robot(ctx, options)


def run_program(prog: Program, ctx: NativeContext) -> None:
    Machine(prog, ctx).run()


@dataclass
class RunResult:
    status: int
    stdout: str
    stderr: str
    error: AprilRuntimeError | CompileErrors | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def run_source(source: str, filename: str = "<input>", stdin: str = "",
               options: RunOptions | None = None, natives: dict[str, NativeModule] | None = None) -> RunResult:
    """Compile and run in-process, capturing output; the exit status is what `april run` would give."""
    out_stream, err = io.StringIO(), io.StringIO()
    try:
        prog = compile_source(source, filename, natives)
    except CompileErrors as e:
        for d in e.diagnostics:
            err.write(format_compile_error(filename, source, d))
        return RunResult(EXIT_COMPILE, "", err.getvalue(), e)
    out = Output(out_stream)
    ctx = make_context(out, io.StringIO(stdin), options)
    status = EXIT_OK
    error = None
    try:
        run_program(prog, ctx)
    except InternalError as e:
        error = e.error
        status = e.error.exit_status
        out.flush()
        err.write(format_runtime_error(filename, source, e.error))
    except AprilRuntimeError as e:
        error = e
        status = e.exit_status
        out.flush()
        err.write(format_runtime_error(filename, source, e))
    finally:
        out.flush()
    return RunResult(status, out_stream.getvalue(), err.getvalue(), error)


def stdout_output() -> Output:
    return Output(sys.stdout)
