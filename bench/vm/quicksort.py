"""Recursive quicksort of 200000 pseudo-random integers: recursion, VAR array parameters, swaps
(twin of quicksort.april)."""

N = 200000


def sort(v: list[int], lo: int, hi: int) -> None:
    while lo < hi:
        pivot = v[(lo + hi) // 2]
        i = lo
        j = hi
        while i <= j:
            while v[i] < pivot:
                i = i + 1
            while v[j] > pivot:
                j = j - 1
            if i <= j:
                t = v[i]
                v[i] = v[j]
                v[j] = t
                i = i + 1
                j = j - 1
        if j - lo < hi - i:
            sort(v, lo, j)
            lo = i
        else:
            sort(v, i, hi)
            hi = j


a = [0] * N
seed = 7
for i in range(0, N):
    seed = (seed * 1103 + 12345) % 1000003
    a[i] = seed
sort(a, 0, N - 1)
check = 0
for i in range(0, N, 1000):
    check = (check * 7 + a[i]) % 1000003
print(a[0], a[N - 1], check)
