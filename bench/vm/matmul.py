"""Matrix product of two 70 x 70 REAL matrices, repeated: two-dimensional arrays, REAL arithmetic
(twin of matmul.april)."""

N = 70
a = [[0.0] * (N + 1) for _ in range(N + 1)]
b = [[0.0] * (N + 1) for _ in range(N + 1)]
c = [[0.0] * (N + 1) for _ in range(N + 1)]
for i in range(1, N + 1):
    for j in range(1, N + 1):
        a[i][j] = float((i + j) % 7) * 0.5
        b[i][j] = float((i * j) % 5) - 1.0
for _round in range(1, 13):
    for i in range(1, N + 1):
        for j in range(1, N + 1):
            s = 0.0
            for k in range(1, N + 1):
                s = s + a[i][k] * b[k][j]
            c[i][j] = s
    a[1][1] = a[1][1] + c[N][N] * 0.001
trace = 0.0
for i in range(1, N + 1):
    trace = trace + c[i][i]
print(f"{trace:f}")
