"""Nested counting loops with MOD: loop control, comparisons, integer arithmetic (twin of loops.april)."""

total = 0
for i in range(1, 3001):
    for j in range(1, 3001):
        if (i * j) % 7 == 3:
            total = total + (i + j) % 13
print(total)
