"""Particles in a box: an array of records with REAL fields, a procedure per step, reflections
(twin of particles.april)."""

N = 500
STEPS = 2000
DT = 0.01


class Particle:
    __slots__ = ("x", "y", "vx", "vy")

    def __init__(self) -> None:
        self.x = self.y = self.vx = self.vy = 0.0


def step(q: Particle) -> None:
    q.vy = q.vy - 9.81 * DT
    q.x = q.x + q.vx * DT
    q.y = q.y + q.vy * DT
    if q.x < 0.0:
        q.x = -q.x
        q.vx = -q.vx
    elif q.x > 10.0:
        q.x = 20.0 - q.x
        q.vx = -q.vx
    if q.y < 0.0:
        q.y = -q.y
        q.vy = -q.vy * 0.9


p = [Particle() for _ in range(N + 1)]
for i in range(1, N + 1):
    p[i].x = float(i % 10) + 0.5
    p[i].y = float(i % 7) + 1.0
    p[i].vx = float(i % 5) - 2.0
    p[i].vy = 0.0
for _s in range(1, STEPS + 1):
    for i in range(1, N + 1):
        step(p[i])
energy = 0.0
for i in range(1, N + 1):
    energy = energy + 0.5 * (p[i].vx * p[i].vx + p[i].vy * p[i].vy) + 9.81 * p[i].y
print(f"{energy:f}")
