"""Recursive Fibonacci: procedure calls and integer arithmetic (the twin of fib.april)."""


def fib(n: int) -> int:
    if n < 2:
        return n
    return fib(n - 1) + fib(n - 2)


print(fib(33))
