"""The instruction set of the APRIL virtual machine: a stack machine in the style of clox.

The bytecode is the contract between the compiler and the VM. The VM does not interpret it
instruction by instruction: it translates each code object once into a Python function
(april_lang/vm/, a template compiler), resolving the operand stack at translation time;
`april disasm` lists the bytecode and `april disasm --python` the translation.

An instruction is (opcode, a, b): a and b are small integers (slot numbers, constant
indices, jump targets, counts) or a kind letter; unused operands are 0. The table
below says what each opcode takes and does; ``debug.py`` prints code with it.

Kinds of arithmetic: ``I`` INTEGER (32-bit signed, checked), ``C`` CARDINAL (32-bit
unsigned, checked), ``L`` LONGINT (64-bit signed, checked), ``Z`` whole numbers of either
INTEGER or CARDINAL (checked against both ranges),
``R`` REAL, ``U`` unchecked whole numbers (FOR loop steps).
"""

from __future__ import annotations

# name -> (operand names, effect)
OPCODES: dict[str, tuple[str, str]] = {
    "CONST": ("k", "push constant k"),
    "POP": ("", "drop the top of the stack"),
    "DUP2": ("", "duplicate the two top entries (a variable reference)"),
    "LOAD_L": ("slot", "push local variable"),
    "STORE_L": ("slot", "pop into local variable"),
    "LOAD_G": ("slot", "push global variable"),
    "STORE_G": ("slot", "pop into global variable"),
    "LOAD_UP": ("depth slot", "push a variable of an enclosing procedure"),
    "STORE_UP": ("depth slot", "pop into a variable of an enclosing procedure"),
    "LOAD_VP": ("slot", "push the variable a local VAR parameter refers to"),
    "STORE_VP": ("slot", "pop into the variable a local VAR parameter refers to"),
    "LOAD_UPVP": ("depth slot", "as LOAD_VP, for a VAR parameter of an enclosing procedure"),
    "STORE_UPVP": ("depth slot", "as STORE_VP, for a VAR parameter of an enclosing procedure"),
    "REF_L": ("slot", "push a reference (container, index) to a local"),
    "REF_G": ("slot", "push a reference to a global"),
    "REF_UP": ("depth slot", "push a reference to a variable of an enclosing procedure"),
    "REF_VP": ("slot", "push the reference held by a local VAR parameter"),
    "REF_UPVP": ("depth slot", "push the reference held by an enclosing VAR parameter"),
    "LOAD_REF": ("", "container, index -> value"),
    "STORE_REF": ("", "container, index, value ->"),
    "ADDR_REF": ("k", "container, index of a pointer -> a reference a VAR ADDRESS formal uses as an ADDRESS"),
    "INDEX": ("lo high", "array, i -> element (index checked against lo..high)"),
    "INDEX_OPEN": ("", "open array, i -> element (index checked against 0..HIGH)"),
    "REF_INDEX": ("lo high", "array, i -> reference to the element"),
    "REF_INDEX_OPEN": ("", "open array, i -> reference to the element"),
    "FIELD": ("k", "record -> field k"),
    "REF_FIELD": ("k", "record -> reference to field k"),
    "DEREF": ("", "pointer -> the record or array it points to (NIL checked)"),
    "REF_DEREF": ("", "pointer to a scalar -> reference to it (NIL checked)"),
    "HIGH": ("", "open array -> its HIGH"),
    "COPY": ("shape", "destination, source -> (deep copy of an array or record, in place)"),
    "COPY_STR": ("", "char array, string constant -> (copy, padded with 0C)"),
    "STR_ARG": ("k", "push string constant k as a fresh ARRAY OF CHAR"),
    "NEW_AGG": ("shape", "push a fresh zero-filled array or record"),
    "TO_BYTES": ("k", "value -> a fresh ARRAY OF BYTE of its bytes (an ARRAY OF BYTE argument; layout k)"),
    "ADD": ("kind", "a, b -> a + b"),
    "SUB": ("kind", "a, b -> a - b"),
    "MUL": ("kind", "a, b -> a * b"),
    "DIV": ("kind", "a, b -> a DIV b (b = 0 is an error)"),
    "MOD": ("kind", "a, b -> a MOD b (b = 0 is an error)"),
    "RDIV": ("", "a, b -> a / b for REALs (b = 0 is an error)"),
    "NEG": ("kind", "a -> -a"),
    "ABS": ("kind", "a -> ABS(a)"),
    "EQ": ("", "a, b -> a = b"),
    "NE": ("", "a, b -> a # b"),
    "LT": ("", "a, b -> a < b"),
    "LE": ("", "a, b -> a <= b"),
    "GT": ("", "a, b -> a > b"),
    "GE": ("", "a, b -> a >= b"),
    "NOT": ("", "a -> NOT a"),
    "SET_OR": ("", "set union"),
    "SET_DIFF": ("", "set difference"),
    "SET_AND": ("", "set intersection"),
    "SET_XOR": ("", "symmetric set difference"),
    "SET_LE": ("", "a <= b: a is a subset of b"),
    "SET_GE": ("", "a >= b: a is a superset of b"),
    "IN": ("lo count", "element, set -> element IN set (a set of count elements from lo)"),
    "INCL": ("lo high", "set, element -> set with element (range checked)"),
    "EXCL": ("lo high", "set, element -> set without element (range checked)"),
    "SET_RANGE": ("lo high", "set, from, to -> set with from..to"),
    "CHECK": ("lo high", "check that the top of the stack lies in lo..high (subranges, VAL, CHR)"),
    "FLOAT": ("", "whole number -> REAL"),
    "TRUNC": ("", "REAL -> whole number (toward zero)"),
    "CAP": ("", "CHAR -> upper-case CHAR"),
    "ODD": ("", "whole number -> ODD(n)"),
    "TO_BOOL": ("", "0 or 1 -> BOOLEAN"),
    "TO_INT": ("", "BOOLEAN or ordinal -> its ordinal number"),
    "BITS": (
        "bits signed",
        "whole number -> the same bits as a bits-wide word, signed or not (type transfer)",
    ),
    "TO_ADDR": ("key", "pointer to the type numbered key -> ADDRESS (SYSTEM)"),
    "CELL": ("", "container, index of a scalar variable -> what a pointer to it holds (ADR)"),
    "CELL_LIST": ("", "container, index of a one-byte variable -> an ARRAY OF BYTE of it, written through"),
    "FROM_ADDR": ("k", "ADDRESS -> pointer to the type of constant k, checked (SYSTEM)"),
    "ADDR_OBJ": ("", "ADDRESS -> what it points to, for = and #"),
    "JUMP": ("target", "continue at target"),
    "JUMP_IF_FALSE": ("target", "pop; continue at target when FALSE"),
    "JUMP_IF_TRUE": ("target", "pop; continue at target when TRUE"),
    "CASE_JUMP": ("table", "pop; continue at the target that table k gives for the value"),
    "CASE_FAIL": ("", "runtime error: no CASE label matches"),
    "CALL": ("code argc", "call procedure code with argc stack entries; push its result if a function"),
    "CALL_NATIVE": ("k argc", "call native procedure k"),
    "CALL_VALUE": ("argc", "procedure value, args -> call it (NIL checked)"),
    "PROC": ("code", "push procedure code as a value"),
    "NATIVE_VAR": ("k", "push the value of a read-only variable of a native module"),
    "TO_NATIVE": ("conv", "convert the top of the stack for a native call (CHAR, string, VAR reference)"),
    "FROM_NATIVE": ("conv", "convert a native call's result (CHAR)"),
    "NEW": ("shape", "push a pointer to a fresh zero-filled variable (NEW(p) stores it into p)"),
    "DISPOSE": ("", "push NIL (DISPOSE(p) stores it into p)"),
    "RETURN": ("", "return from a proper procedure"),
    "RETURN_VALUE": ("", "pop; return it"),
    "NO_RETURN": ("", "runtime error: function ended without RETURN"),
    "HALT": ("", "end the program"),
}

# Opcodes that transfer control: their operand a is an instruction index.
JUMPS = {"JUMP", "JUMP_IF_FALSE", "JUMP_IF_TRUE"}
# Opcodes after which control never falls through.
TERMINATORS = {"JUMP", "CASE_JUMP", "CASE_FAIL", "RETURN", "RETURN_VALUE", "NO_RETURN", "HALT"}
