"""The sieve of Eratosthenes, repeated: a BOOLEAN array, nested loops, WHILE (twin of sieve.april)."""

N = 200000
flags = [False] * (N + 1)
for _round in range(1, 9):
    for i in range(0, N + 1):
        flags[i] = True
    flags[0] = False
    flags[1] = False
    i = 2
    while i * i <= N:
        if flags[i]:
            k = i * i
            while k <= N:
                flags[k] = False
                k = k + i
        i = i + 1
count = 0
for i in range(0, N + 1):
    if flags[i]:
        count = count + 1
print(count)
