"""Strings as character arrays: fill, reverse in place, compare and count characters through a
parameter (twin of strings.april)."""

LEN = 60


def reverse(s: list[str]) -> None:
    i = 0
    j = len(s) - 1
    while i < j:
        c = s[i]
        s[i] = s[j]
        s[j] = c
        i += 1
        j -= 1


def vowels_of(s: list[str]) -> int:
    n = 0
    for i in range(0, len(s)):
        c = s[i].upper()
        if c == "A" or c == "E" or c == "I" or c == "O" or c == "U":
            n += 1
    return n


a = [" "] * LEN
vowels = 0
same = 0
for round_ in range(1, 30001):
    for i in range(0, LEN):
        a[i] = chr(ord("a") + (i * 7 + round_) % 26)
    b = a[:]
    reverse(b)
    vowels = vowels + vowels_of(b[:])
    if a[0] == b[LEN - 1]:
        same += 1
print(vowels, same)
