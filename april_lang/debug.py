"""The disassembler: bytecode listed instruction by instruction with its source line (`april disasm`),
and what the VM translates each code object into (`april disasm --python`)."""

from __future__ import annotations

from typing import Any

from april_lang.ast import Pos
from april_lang.chunk import Code, Program
from april_lang.opcodes import OPCODES


def operand_text(prog: Program, op: str, a: Any, b: Any) -> str:
    names = OPCODES.get(op, ("", ""))[0].split()
    if not names:
        return ""
    text = " ".join(str(x) for x in (a, b)[: len(names)])
    if op == "CONST" or op == "STR_ARG":
        return f"{a} ({prog.constants[a]!r})"
    if op == "CALL":
        return f"{a} ({prog.codes[a].name}) argc={b}"
    if op == "CALL_NATIVE":
        nat = prog.natives[a]
        return f"{a} ({nat.module}.{nat.name}) argc={b}"
    if op == "PROC":
        return f"{a} ({prog.codes[a].name})"
    if op == "NATIVE_VAR":
        m, n, _ = prog.native_vars[a]
        return f"{a} ({m}.{n})"
    if op == "CASE_JUMP":
        table, ranges, default = prog.constants[a]
        arms = ", ".join(f"{k}->{v}" for k, v in sorted(table.items()))
        arms += "".join(f", {lo}..{hi}->{t}" for lo, hi, t in ranges)
        return f"{{{arms}}} else->{default}"
    return text


def header(prog: Program, index: int) -> str:
    code: Code = prog.codes[index]
    kind = "module body" if index == 0 or code.is_body else "procedure"
    params = f" params={','.join(code.params)}" if code.params else ""
    where = f", {code.file}" if code.file is not None else ""
    return f"== {kind} {code.name} (code {index}, level {code.level}, {code.nslots} slots{params}{where}) =="


def disassemble_code(prog: Program, index: int) -> str:
    code: Code = prog.codes[index]
    lines = prog.source_of(code).splitlines()
    out = [header(prog, index)]
    last_line = -1
    for i, ((op, a, b), pos) in enumerate(zip(code.instrs, code.positions, strict=False)):
        if pos.line != last_line and 1 <= pos.line <= len(lines):
            out.append(f"{pos.line:5d}| {lines[pos.line - 1].strip()}")
            last_line = pos.line
        out.append(f"  {i:04d} {pos.line:4d}:{pos.col:<3d} {op:<15s} {operand_text(prog, op, a, b)}".rstrip())
    return "\n".join(out) + "\n"


def disassemble_program(prog: Program) -> str:
    parts = [disassemble_code(prog, i) for i in range(len(prog.codes))]
    return "\n".join(parts)


def translation_of(prog: Program, index: int) -> str:
    """The Python function the VM makes of code object index, each line marked with the APRIL
    position it comes from (where that changes), under the APRIL source line."""
    from april_lang.vm import body_private_globals
    from april_lang.vm.translator import Translator

    code = prog.codes[index]
    lines = prog.source_of(code).splitlines()
    tr = Translator(
        prog, index, f"<april {code.name}>", body_private_globals(prog) if index == 0 else frozenset()
    )
    generated = tr.translate().splitlines()
    out = [header(prog, index)]
    last: Pos | None = None
    for text, pos in zip(generated, tr.positions, strict=False):
        if pos is not None and pos != last:
            if (last is None or pos.line != last.line) and 1 <= pos.line <= len(lines):
                out.append(f"{pos.line:5d}| {lines[pos.line - 1].strip()}")
            out.append(f"{text:<72s} # {pos.line}:{pos.col}")
            last = pos
        else:
            out.append(text)
    return "\n".join(out) + "\n"


def translate_program(prog: Program) -> str:
    return "\n".join(translation_of(prog, i) for i in range(len(prog.codes)))
