"""The command line (docs/contract.md, Command line): april run | check | disasm | repl | lsp | test |
sweep | serve.

Exit status: 0 success, 1 compile error, 2 usage error, 3 runtime error, 4 safety stop.
No Python traceback ever reaches the user: an internal failure is reported as an
"internal error" with exit status 3.
"""

from __future__ import annotations

import io
import math
import os
import sys
import warnings

from april_lang.errors import (
    EXIT_COMPILE,
    EXIT_OK,
    EXIT_RUNTIME,
    EXIT_USAGE,
    AprilRuntimeError,
    CompileErrors,
    Diagnostic,
    format_compile_error,
    format_runtime_error,
)

TYPE_CHECKING = False  # (typing's own flag would import typing: about 2 ms of every start)
if TYPE_CHECKING:
    import argparse
    from typing import Any, TextIO

    from links.robot_file import RobotFile
    from sim.kinematics import ArmModel

USAGE = """usage: april run FILE [--trace CSV] [--plot PNG] [--replay HTML] [--snapshot PNG] [--gui]
                          [--period MS] [--seed N] [--max-steps N] [--max-instructions N] [--cell TOML]
                          [--set NAME=VALUE ...] [--realtime] [--robot TOML] [-I DIR]...
       april check FILE [-I DIR]...     (FILE may be a definition module, Name.def)
       april disasm FILE [--python] [-I DIR]...
       april repl [--gui] [--period MS] [--seed N] [--max-steps N] [--max-instructions N] [--cell TOML]
                  [--realtime] [--robot TOML] [-I DIR]...
       april lsp [-I DIR]...   (the language server, for editors: docs/editors.md)
       april test [PATH ...] [--update] [-j N] [--junit FILE] [-k PATTERN] [--timeout S]
       april sweep FILE [--period LIST] [--seed LIST] [--cell FILE ...] [--set NAME=V1,V2 ...]
                        [--max-steps N] [--max-instructions N] [-j N] [--ray ADDRESS] [-o CSV]
                        [--plot PNG] [--figures LIST] [--timeout S] [--robot TOML]
       april serve --egm HOST:PORT --netft HOST:PORT [--proximity HOST:PORT] [--cell TOML] [--seed N]
                   [--drop P] [--delay MS] [--comm-timeout S]     (the cell on the network: docs/links.md)
       april            (the same as april repl)
  -I DIR: look for imported user modules (Name.def, Name.mod) in DIR too; APRIL_PATH as well"""


EXIT_NO_TESTS = 5  # `april test` found nothing to test (pytest's own status for that)


def usage_of(command: str) -> str:
    """The usage of one command (its lines of USAGE, and the note on -I if it takes -I); all
    of USAGE for a word that is no command."""
    lines = USAGE.split("\n")
    start = next((i for i, line in enumerate(lines) if line[7:].startswith(f"april {command} ")), None)
    if not command or start is None:
        return USAGE
    end = start + 1
    while end < len(lines) and lines[end].startswith(" " * 8) and not lines[end][7:].startswith("april"):
        end += 1  # the lines that continue the command's
    block = ["usage: " + lines[start][7:], *lines[start + 1 : end]]
    note = [line for line in lines if line.startswith("  -I DIR")] if "-I DIR" in "".join(block) else []
    return "\n".join(block + note + ["  april -h: every command; april COMMAND -h: its options"])


class UsageError(Exception):
    pass


class FileUsageError(UsageError):
    """A usage error at a position in a file the command line named (a bad --cell file):
    reported as FILE:LINE:COL: error: ..., without the usage text."""


class HelpRequested(Exception):
    """-h or --help after a command: its help text, which main prints on standard output."""


def plain_run(argv: list[str]) -> argparse.Namespace | None:
    """`april run FILE`, `april repl` or `april` and nothing more: the namespace argparse would make
    (its defaults, which tests/test_cli.py holds to cli_options), without importing and building it."""
    if argv == []:
        return PlainArgs({"command": None})  # type: ignore[return-value]
    if argv == ["repl"]:
        defaults: dict[str, object] = {
            "command": "repl", "gui": False, "period": 28, "seed": 0, "max_steps": None, "cell": None,
            "includes": [], "max_instructions": None, "realtime": False, "robot": None,
        }  # fmt: skip
        return PlainArgs(defaults)  # type: ignore[return-value]
    if len(argv) != 2 or argv[0] != "run" or argv[1].startswith("-"):
        return None
    defaults = {
        "command": "run", "file": argv[1], "trace": None, "plot": None, "snapshot": None, "params": [],
        "replay": None, "max_instructions": None, "gui": False, "period": 28, "seed": 0,
        "max_steps": None, "cell": None, "includes": [], "realtime": False, "robot": None,
    }  # fmt: skip
    return PlainArgs(defaults)  # type: ignore[return-value]


class PlainArgs:
    """The namespace of plain_run (types.SimpleNamespace's import: 0.3 ms)."""

    def __init__(self, values: dict[str, object]):
        self.__dict__.update(values)


def module_installed(name: str) -> bool:
    import importlib.util  # (3 ms of imports a plain run need not pay)

    return importlib.util.find_spec(name) is not None


def version() -> str:
    from importlib import metadata

    try:
        return metadata.version("april-lang")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def check_cell_options(args: argparse.Namespace) -> None:
    if not 1 <= args.period <= 28:
        raise UsageError(f"--period must be between 1 and 28 ms, found {args.period}")
    if args.seed < 0:
        raise UsageError(f"--seed must be 0 or more, found {args.seed}")
    if args.max_steps is not None and args.max_steps < 1:
        raise UsageError(f"--max-steps must be a positive number, found {args.max_steps}")
    if args.gui and not os.environ.get("DISPLAY"):
        raise UsageError("--gui needs a display: DISPLAY is not set")
    arm = None
    if args.robot is not None:
        arm = check_robot_file(args, [args.period]).arm.model
    if args.cell is not None or arm is not None:
        check_cell_file(args.cell, arm, args.robot)


def check_robot_file(args: argparse.Namespace, periods: list[int]) -> RobotFile:
    """Read the robot file now, and hold the control periods to whole cycles of its link
    (docs/robots.md): a bad file or period stops the run before anything moves."""
    from links.robot_file import RobotFileError, load_robot_file

    if not args.robot:
        raise UsageError("--robot needs a file name")
    if getattr(args, "gui", False):
        raise UsageError("--gui shows the simulated cell; with --robot the arm is the robot's")
    if getattr(args, "realtime", False):
        raise UsageError("--robot runs on the robot's own clock; --realtime paces the simulated cell")
    try:
        robot = load_robot_file(args.robot)
    except RobotFileError as e:
        raise FileUsageError(str(e)) from None
    for period in periods:
        try:
            robot.cycles_per_period(period)
        except ValueError as e:
            raise UsageError(str(e)) from None
    return robot


def check_cell_file(path: str | None, arm: ArmModel | None = None, robot: str = "") -> None:
    """Read the workcell file now (the lab cell's if None), so that a bad one stops the run
    before anything moves; with a robot file (`robot`), the start pose and reach are checked
    against its arm, and a message says so."""
    from sim.workcell import DEFAULT_CELL, WorkcellError, load_workcell

    if path is not None and not path:
        raise UsageError("--cell needs a file name")
    try:  # (the reader says a folder, a FIFO, a missing or unreadable file without a raw [Errno])
        load_workcell(DEFAULT_CELL if path is None else path, arm)
    except WorkcellError as e:
        raise FileUsageError(f"{e} (with the arm of {robot})" if robot else str(e)) from None


def check_output_path(option: str, path: str) -> None:
    """A file the run will write must be writable now: a missing folder, a folder, a device or
    a pipe, or a path that cannot be written is a usage error before anything runs, not a
    failure (or a hang) at the end of the run (runtime/outfile.py says why)."""
    from april_lang.runtime.outfile import output_problem

    problem = output_problem(path)
    if problem is not None:
        raise UsageError(f"{option} {path}: {problem}")


def check_outputs(outputs: list[tuple[str, str]], inputs: list[str]) -> None:
    """No two outputs on one path (the second would replace the first) and no output on a file
    the run reads (the program, a module, the workcell): each is a usage error before the run."""
    from april_lang.runtime.outfile import same_place

    for k, (option, path) in enumerate(outputs):
        for other, earlier in outputs[:k]:
            if same_place(path, earlier):
                raise UsageError(f"{option} {path}: the same file as {other} {earlier}")
        for source in inputs:
            if same_place(path, source):
                raise UsageError(f"{option} {path}: is {source}, a file the run reads")


class BadSourceByte(Exception):
    """A program file with a byte that is not UTF-8: a compile error at that byte."""


def read_source(path: str) -> str:
    from april_lang.source_file import SourceError, read_source_file

    try:
        return read_source_file(path)
    except SourceError as e:
        if e.line:
            raise BadSourceByte(f"{path}:{e.line}:{e.col}: error: {e.message}\n") from None
        raise UsageError(f"{path}: {e.message}") from None


def report_compile_errors(path: str, source: str, e: CompileErrors, err: TextIO) -> int:
    for d in e.diagnostics:
        err.write(format_compile_error(path, source, d))
    return EXIT_COMPILE


RUN_OUTPUTS = ("trace", "plot", "snapshot", "replay")  # the files `april run` writes


def cmd_run(args: argparse.Namespace, out: TextIO, err: TextIO, stdin: TextIO) -> int:
    from april_lang import program_cache
    from april_lang.driver import (
        Output,
        RunOptions,
        compile_source,
        make_context,
        module_loader,
        write_warnings,
    )
    from april_lang.vm import InternalError, Machine

    check_cell_options(args)
    for opt in RUN_OUTPUTS:
        value = getattr(args, opt)
        if value is not None and not value:
            raise UsageError(f"--{opt} needs a file name")
        if value:
            check_output_path(f"--{opt}", value)
    if args.plot and not module_installed("matplotlib"):
        raise UsageError("--plot needs matplotlib, which is not installed: pip install 'april-lang[plot]'")
    max_instructions(args)  # (checked before the cache is looked at)
    source = read_source(args.file)
    loader = module_loader(args.file, args.includes)
    budget = args.max_instructions is not None  # the translation counts instructions
    cached = program_cache.load(args.file, source, loader, budget)
    if cached is not None:
        err.write(cached.warnings)
        prog = cached.program
    else:
        warnings: list[Diagnostic] = []
        try:
            prog = compile_source(source, args.file, warnings=warnings, loader=loader)
        except CompileErrors as e:
            write_warnings(err, args.file, source, warnings)
            return report_compile_errors(args.file, source, e, err)
        printed = io.StringIO()
        write_warnings(printed, args.file, source, warnings)
        err.write(printed.getvalue())
    outputs = [(f"--{opt}", getattr(args, opt)) for opt in RUN_OUTPUTS if getattr(args, opt)]
    if outputs:
        check_outputs(outputs, [args.file, *([args.cell] if args.cell else []), *loader.read_files])
    options = RunOptions(
        args.trace, args.plot, args.snapshot, args.gui, args.period, args.seed, args.max_steps, args.cell,
        replay=args.replay, program=args.file, realtime=args.realtime,
    )  # fmt: skip
    options.params = parse_params(args.params)
    options.max_instructions = args.max_instructions
    options.robot = args.robot
    if args.gui:
        out = stdout_apart_from_pybullet(out)
    live = live_status_line(err)  # on a terminal: the line, and both streams clearing it first
    if live is not None:
        out, err = live.wrap(out), live.wrap(err)
    output = Output(out)
    ctx = make_context(output, stdin, options, err, args.file)
    status = EXIT_OK
    previous = catch_termination()
    try:
        if live is not None:
            live.line.robot_of = lambda: ctx.robot_instance
            ctx.make_robot = started_with(ctx.make_robot, live.line.start)
        try:
            machine = Machine(prog, ctx, cached.compiled if cached is not None else None)
            if cached is None:
                program_cache.store(args.file, source, loader, budget, printed.getvalue(), machine)
            machine.run(output.flush)
        finally:
            if live is not None:
                live.line.stop()
    except InternalError as e:
        output.flush()
        err.write(format_runtime_error(args.file, source, e.error))
        status = EXIT_RUNTIME
    except AprilRuntimeError as e:
        output.flush()
        err.write(format_runtime_error(args.file, source, e))
        status = e.exit_status
    finally:
        output.flush()
        try:
            written = finish_robot(ctx, err)
        finally:
            discard_stray_outputs()
            restore_signals(previous)
    if not written and status == EXIT_OK:
        status = EXIT_RUNTIME  # the program ran, but an output file it was asked for is lost
    return status


def discard_stray_outputs() -> None:
    """The temporary files of outputs the run was stopped while making (runtime/outfile.py;
    a run that made none never imported it)."""
    outfile = sys.modules.get("april_lang.runtime.outfile")
    if outfile is not None:
        outfile.discard_pending()


class LiveStatus:
    """The live status line of a run on a terminal (april_lang/status_line.py) and the wrapping
    of the streams that share its terminal."""

    def __init__(self, err: TextIO):
        from april_lang.status_line import StatusLine

        self.terminal = err
        self.line = StatusLine(err, lambda: None)

    def wrap(self, stream: TextIO) -> TextIO:
        from april_lang.status_line import Cleared

        same_terminal = stream is self.terminal or _isatty(stream)
        return Cleared(stream, self.line) if same_terminal else stream  # type: ignore[return-value]


def started_with(make_robot: Any, start: Any) -> Any:
    """make_robot, and the status line started once the robot is made: a run that moves no arm
    starts no line and no thread (status_line.py)."""

    def make() -> Any:
        robot = make_robot()
        start()
        return robot

    return make


def live_status_line(err: TextIO) -> LiveStatus | None:
    from april_lang.status_line import wanted

    return LiveStatus(err) if wanted(err) else None


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def parse_params(items: list[str]) -> dict[str, float]:
    """--set NAME=VALUE options: the values Params.Param reads (a number each)."""
    params = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.isidentifier():
            raise UsageError(f"--set needs NAME=VALUE, found {item!r}")
        try:
            params[name] = float(value)
        except ValueError:
            raise UsageError(f"--set {name}: {value!r} is not a number") from None
        if not math.isfinite(params[name]):
            raise UsageError(f"--set {name}: {value!r} is not a finite number")
    return params


TERMINATING = ("SIGTERM", "SIGHUP")


def catch_termination() -> dict[int, object]:
    """SIGTERM and SIGHUP end a run as Ctrl-C does: the arm stopped, the trace's last row and
    status written, a message, exit status 3. Only the main thread can set handlers; elsewhere
    (a run inside a test's thread) nothing changes. Returns the handlers to put back."""
    import _signal  # (the signal module is this and enums: enum's import costs a start 1 ms)

    from april_lang.vm import terminated_by

    previous: dict[int, object] = {}
    for name in TERMINATING:
        signum = getattr(_signal, name, None)
        if signum is None:
            continue
        kind = terminated_by(name)

        def handler(_signum: int, _frame: object, kind: type[BaseException] = kind) -> None:
            raise kind()

        try:
            previous[signum] = _signal.signal(signum, handler)
        except ValueError:  # not the main thread
            break
    return previous


def restore_signals(previous: dict[int, object]) -> None:
    import _signal

    for signum, handler in previous.items():
        _signal.signal(signum, handler)


def stdout_apart_from_pybullet(out: TextIO) -> TextIO:
    """pybullet's GUI prints its own chatter with the C library's printf on file descriptor 1,
    which would mix with the program's output: point descriptor 1 at /dev/null and give the
    program a stream on a duplicate of the real standard output."""
    if out is not sys.stdout:
        return out
    out.flush()
    real = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.close(devnull)
    sys.stdout = open(real, "w", encoding=out.encoding or "utf-8", errors="replace")  # noqa: SIM115
    return sys.stdout


def finish_robot(ctx: object, err: TextIO) -> bool:
    """Let the robot runtime write its trace/plot files and stop the simulator, if it was started.

    A program that never used the robot but asked for --trace, --plot or --snapshot gets the cell
    started now, so that the files it asked for are written (the cell at READY, a trace of its
    header row, an empty plot)."""
    robot = getattr(ctx, "robot_instance", None)
    options = getattr(ctx, "options", None)
    wanted = options is not None and (
        options.plot or options.snapshot or getattr(options, "replay", None) or options.trace
    )
    # (a robot over the network is not connected to only for the files: one that failed to
    # connect would wait its connect timeout again)
    if robot is None and wanted and not getattr(options, "robot", None):
        try:
            robot = ctx.robot  # type: ignore[attr-defined]
        except Exception as e:  # noqa: BLE001 -- reported, the program's result stands
            err.write(f"april: warning: cannot start the cell for --plot/--snapshot/--replay: {e}\n")
            return True
    if robot is not None and hasattr(robot, "close"):
        try:
            robot.close()
        except OSError as e:  # an output file that could not be written: an error of the run
            err.write(f"april: error: {e.strerror or e}\n")
            return False
        except Exception as e:  # noqa: BLE001 -- a failing shutdown must not hide the program's result
            err.write(f"april: warning: robot shutdown failed: {e}\n")
    return True


def cmd_check(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from april_lang.driver import check_source, write_warnings

    source = read_source(args.file)
    warnings: list[Diagnostic] = []
    try:
        check_source(source, args.file, includes=args.includes, warnings=warnings)
    except CompileErrors as e:
        write_warnings(err, args.file, source, warnings)
        return report_compile_errors(args.file, source, e, err)
    write_warnings(err, args.file, source, warnings)
    return EXIT_OK


def cmd_disasm(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from april_lang.debug import disassemble_program, translate_program
    from april_lang.driver import compile_source

    source = read_source(args.file)
    try:
        prog = compile_source(source, args.file, includes=args.includes)
    except CompileErrors as e:
        return report_compile_errors(args.file, source, e, err)
    out.write(translate_program(prog) if args.python else disassemble_program(prog))
    return EXIT_OK


MAX_TIMEOUT_S = 7 * 24 * 3600.0  # a week: beyond it a timer is no bound (and setitimer overflows)


def check_timeout(seconds: float) -> None:
    """--timeout S (test, sweep): a number of seconds, more than 0 and at most a week."""
    if not 0 < seconds <= MAX_TIMEOUT_S:  # (NaN fails every comparison)
        raise UsageError(f"--timeout needs seconds, above 0 and at most {MAX_TIMEOUT_S:.0f}, found {seconds}")


def max_instructions(args: argparse.Namespace) -> int | None:
    """--max-instructions N (run, repl, sweep): None, or a positive number."""
    if args.max_instructions is not None and args.max_instructions < 1:
        raise UsageError(f"--max-instructions must be a positive number, found {args.max_instructions}")
    return args.max_instructions


def cmd_repl(args: argparse.Namespace | None, out: TextIO, err: TextIO, stdin: TextIO) -> int:
    from april_lang.driver import RunOptions
    from april_lang.repl import run_repl

    options = RunOptions()
    if args is not None and args.command == "repl":
        check_cell_options(args)
        options = RunOptions(
            gui=args.gui,
            period_ms=args.period,
            seed=args.seed,
            max_steps=args.max_steps,
            cell=args.cell,
            includes=args.includes,
            max_instructions=max_instructions(args),
            realtime=args.realtime,
            robot=args.robot,
        )
    return run_repl(stdin, out, err, options)


def cmd_lsp(args: argparse.Namespace) -> int:
    from april_lang.lsp.server import serve

    return serve(args.includes)


def cmd_test(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Golden-output tests (april_lang/golden.py): a line per program, diffs, the summary line."""
    from april_lang import golden

    jobs = args.jobs if args.jobs is not None else os.cpu_count() or 1
    if jobs < 1:
        raise UsageError(f"-j needs a positive number, found {jobs}")
    check_timeout(args.timeout)
    try:
        cases = golden.find_cases(args.paths, args.pattern, update=args.update)
    except FileNotFoundError as e:
        raise UsageError(str(e)) from None
    if args.junit:
        check_output_path("--junit", args.junit)  # before the tests run, not after them
        check_outputs([("--junit", args.junit)], golden.case_files(cases))
    if not cases:
        err.write(golden.nothing_to_test(args.paths, args.pattern, args.update))
        return EXIT_NO_TESTS
    results = []
    for result in golden.judge_all(cases, jobs, args.timeout, write=args.update):
        results.append(result)
        out.write(golden.report(result))
        out.flush()
    if args.update:
        changed = sum(len(r.updated) for r in results)
        out.write(f"{changed} golden file{'s' if changed != 1 else ''} changed\n")
        err.write(golden.left_out(args.paths))
    out.write(golden.summary(results) + "\n")
    if args.junit:
        with open(args.junit, "w", encoding="utf-8") as f:
            f.write(golden.junit_xml(results))
    return 1 if any(r.verdict == "failed" for r in results) else EXIT_OK


def cmd_sweep(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """A campaign (april_lang/sweep.py): a CSV row per run, to -o CSV or standard output."""
    from pathlib import Path

    from april_lang import sweep

    read_source(args.file)  # a usage error now, not one per run
    for cell in args.cell if args.robot is None else []:  # (with --robot: checked with its arm below)
        check_cell_file(cell)  # a bad workcell file is a usage error now, not one per run
    workers = args.jobs if args.jobs is not None else sweep.default_workers()
    if args.robot is not None:
        if workers > 1 and args.jobs is not None:
            raise UsageError("--robot drives one arm: its runs go one at a time (-j 1)")
        workers = 1
    if workers < 1 or (args.max_steps is not None and args.max_steps < 1):
        raise UsageError("-j and --max-steps need a positive number")
    check_timeout(args.timeout)
    if args.plot and not module_installed("matplotlib"):
        raise UsageError("--plot needs matplotlib, which is not installed: pip install 'april-lang[plot]'")
    if args.figures is not None and not args.plot:
        raise UsageError("--figures says what --plot draws: give --plot PNG too")
    outputs = [(option, path) for option, path in (("-o", args.out), ("--plot", args.plot)) if path]
    for option, path in outputs:
        check_output_path(option, path)  # before the campaign's runs, not after them
    try:
        program = Path(args.file)
        check_outputs(outputs, [*sweep.shipped(program), *args.cell])
        periods = sweep.parse_ints(args.period, "--period", *sweep.PERIODS) if args.period else None
        seeds = sweep.parse_ints(args.seed, "--seed", *sweep.SEEDS) if args.seed else None
        sets = [sweep.parse_set(item) for item in args.params]
        figures = sweep.parse_figures(args.figures) if args.figures is not None else None
        extra = ["--max-steps", str(args.max_steps)] if args.max_steps else []
        if args.robot is not None:  # one arm: its runs one after another
            arm = check_robot_file(args, [int(p) for p in periods or ["28"]]).arm.model
            for cell in args.cell or [None]:
                check_cell_file(cell, arm, args.robot)  # the start pose and the reach: the robot's arm's
            extra += ["--robot", args.robot]
        if max_instructions(args) is not None:
            extra += ["--max-instructions", str(args.max_instructions)]
        jobs = sweep.plan(program, periods, seeds, args.cell, sets, extra, args.timeout)
        rows = sweep.sweep(jobs, workers, args.ray, progress=err)
    except sweep.SweepError as e:
        raise UsageError(str(e)) from None
    status = EXIT_OK
    if args.out:
        try:
            with open(args.out, "w", encoding="utf-8", newline="") as f:
                sweep.write_csv(rows, f)
        except OSError as e:  # (after the runs: their rows go to standard output instead)
            err.write(f"april: error: cannot write -o {args.out}: {e.strerror or e}; the rows follow\n")
            sweep.write_csv(rows, out)
            status = EXIT_RUNTIME
    else:
        sweep.write_csv(rows, out)
    if args.plot:
        try:
            sweep.plot(rows, list(jobs[0].variation), args.plot, figures, warn=lambda m: print(m, file=err))
        except OSError as e:
            err.write(f"april: error: cannot write the plot {args.plot}: {e.strerror or e}\n")
            status = EXIT_RUNTIME
    return status


def cmd_serve(args: argparse.Namespace, err: TextIO) -> int:
    """The simulated cell on the network (links/serve.py): the options checked, then served."""
    from links.serve import ServeOptions, serve
    from links.wire import parse_address

    def address(option: str) -> tuple[str, int]:
        try:
            return parse_address(getattr(args, option))
        except ValueError as e:
            raise UsageError(f"--{option}: {e}") from None

    egm, netft = address("egm"), address("netft")
    if egm[1] == 0:
        raise UsageError("--egm needs the port the EGM sensor listens on, not 0")
    proximity = None if args.proximity is None else address("proximity")
    if not 0.0 <= args.drop < 1.0:
        raise UsageError(f"--drop must be from 0 to less than 1, found {args.drop:g}")
    if not 0.0 <= args.delay <= 10_000.0 or not 0.0 < args.comm_timeout <= 3600.0:
        raise UsageError("--delay needs 0 to 10000 ms and --comm-timeout more than 0 s (at most 3600)")
    if args.seed < 0:
        raise UsageError(f"--seed must be 0 or more, found {args.seed}")
    if args.cell is not None:
        check_cell_file(args.cell)
    options = ServeOptions(
        egm, netft, proximity, args.cell, args.seed,
        args.drop, args.delay / 1000.0, args.comm_timeout,
    )  # fmt: skip
    return serve(options, err)


def main(
    argv: list[str] | None = None,
    out: TextIO | None = None,
    err: TextIO | None = None,
    stdin: TextIO | None = None,
) -> int:
    out = out or sys.stdout
    err = err or sys.stderr
    stdin = stdin or sys.stdin
    argv = sys.argv[1:] if argv is None else argv
    # numpy's RuntimeWarnings (an overflow, a NaN compared) name Python files and lines: they are
    # the implementation's, not the user's; what a program must hear of is a runtime error
    warnings.simplefilter("ignore", RuntimeWarning)
    try:
        if argv and argv[0] in ("-h", "--help", "help"):
            out.write(USAGE + "\n  april COMMAND -h: a command's options and their defaults\n")
            return EXIT_OK
        if argv and argv[0] in ("-V", "--version"):
            out.write(f"april {version()}\n")
            return EXIT_OK
        args = plain_run(argv)
        if args is None:
            from april_lang.cli_options import make_parser  # argparse: 3 ms a plain run need not pay

            args = make_parser(argv[0] if argv else None).parse_args(argv)
        if args.command in (None, "repl"):
            return cmd_repl(args, out, err, stdin)
        if args.command == "run":
            return cmd_run(args, out, err, stdin)
        if args.command == "check":
            return cmd_check(args, out, err)
        if args.command == "lsp":
            return cmd_lsp(args)
        if args.command == "test":
            return cmd_test(args, out, err)
        if args.command == "sweep":
            return cmd_sweep(args, out, err)
        if args.command == "serve":
            return cmd_serve(args, err)
        return cmd_disasm(args, out, err)
    except HelpRequested as e:
        out.write(str(e))
        return EXIT_OK
    except FileUsageError as e:
        err.write(f"{e}\n")
        return EXIT_USAGE
    except UsageError as e:
        err.write(f"april: {e}\n{usage_of(argv[0] if argv else '')}\n")
        return EXIT_USAGE
    except BadSourceByte as e:
        err.write(str(e))
        return EXIT_COMPILE
    except KeyboardInterrupt as e:
        err.write(f"april: {getattr(e, 'message', 'interrupted')}\n")
        return EXIT_RUNTIME
    except CompileErrors as e:
        for d in e.diagnostics:
            err.write(f"april: error: {d.pos}: {d.message}\n")
        return EXIT_COMPILE
    except Exception as e:  # noqa: BLE001 -- never a traceback (docs/contract.md)
        err.write(f"april: internal error: {type(e).__name__}: {e}\n")
        return EXIT_RUNTIME


def entry() -> None:
    sys.exit(main())


if __name__ == "__main__":
    entry()
