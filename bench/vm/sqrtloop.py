"""A REAL loop calling sqrt: floating point and a library call per iteration (twin of sqrtloop.april)."""

from math import sqrt

total = 0.0
x = 0.0
for _ in range(1, 4000001):
    x = x + 0.5
    total = total + sqrt(x) / (1.0 + x * 0.001)
print(f"{total:f}")
