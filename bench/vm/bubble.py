"""Bubble sort of 3000 pseudo-random integers: array indexing and swaps (twin of bubble.april)."""

N = 3000
a = [0] * (N + 1)
seed = 42
for i in range(1, N + 1):
    seed = (seed * 1103 + 12345) % 65536
    a[i] = seed
for last in range(N, 1, -1):
    for k in range(1, last):
        if a[k] > a[k + 1]:
            t = a[k]
            a[k] = a[k + 1]
            a[k + 1] = t
check = 0
for i in range(1, N + 1):
    check = (check * 31 + a[i]) % 1000003
print(a[1], a[N], check)
