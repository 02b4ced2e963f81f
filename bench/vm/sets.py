"""Sets of small numbers: INCL, EXCL, IN, union and intersection in a loop (twin of sets.april)."""

count = 0
for i in range(1, 300001):
    s = set()
    t = set()
    for k in range(0, 16):
        if (i + k) % 3 == 0:
            s.add(k)
        if (i * k) % 5 < 2:
            t.add(k + 16)
    u = s | t
    u.discard(i % 32)
    if i % 16 in u:
        count = count + 1
    if not s & t:
        count = count + 2
print(count)
