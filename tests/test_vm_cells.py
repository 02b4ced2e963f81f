"""ADR of a scalar variable: the Cell a pointer to it holds (vm/support.py f_cell)."""

from __future__ import annotations

from april_lang.vm import support


def test_every_adr_of_a_variable_gives_the_same_cell():
    frame = [0, 7]
    cell = support.f_cell(frame, 1)
    assert support.f_cell(frame, 1) is cell  # pointers to it compare equal
    assert support.f_cell(frame, 0) is not cell
    assert support.f_cell([0, 7], 1) is not cell  # another frame's variable
    cell[0] = 9
    assert frame[1] == 9 and cell[0] == 9


def test_cells_no_pointer_holds_are_let_go():
    start = len(support.CELLS)
    kept = [support.f_cell([i], 0) for i in range(100)]
    for i in range(50_000):  # a procedure called often, taking ADR of its local
        support.f_cell([i], 0)
    assert len(support.CELLS) < max(2 * support.CELLS_LIMIT[0], start + 10_000)
    assert support.CELLS_LIMIT[0] <= 16_384
    assert all(support.f_cell(c.c, 0) is c for c in kept)  # those still held stay the same


def test_a_one_byte_variable_as_a_var_array_of_byte_writes_through():
    frame = [0, 65]
    cells = support.f_cell_list(frame, 1)
    assert list(cells) == [65] and len(cells) == 1
    cells[0] = 66
    assert frame[1] == 66
    cells[:] = [67]
    assert frame[1] == 67 and cells[0] == 67
