"""All solutions of the N queens problem by backtracking: recursion, BOOLEAN arrays, a nested
function reaching its parent's variables (twin of queens.april)."""

N = 10


def solutions() -> int:
    col = [True] * N
    up = [True] * (2 * N - 1)
    down = [True] * (2 * N - 1)
    count = 0

    def place(row: int) -> None:
        nonlocal count
        if row == N:
            count += 1
            return
        for c in range(0, N):
            if col[c] and up[row + c] and down[row - c + N - 1]:
                col[c] = False
                up[row + c] = False
                down[row - c + N - 1] = False
                place(row + 1)
                col[c] = True
                up[row + c] = True
                down[row - c + N - 1] = True

    place(0)
    return count


print(solutions(), solutions())
