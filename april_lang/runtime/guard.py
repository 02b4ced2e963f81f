"""The stability guard of every force CompMove: sustained oscillation and intermittent contact.

A damping loop with a gain past what its contact allows does one of two things: it rings
with a growing amplitude until the correction's bound holds it in a limit cycle, or, on a
rigid surface, it bounces, making and breaking contact. Neither ends by itself, and both
leave the program's end condition to come (or not) with the arm shaking on the surface.
The guard watches the error of each controlled force axis, period by period:

- oscillation: over the last WINDOW seconds (at least MIN_PERIODS periods), the error
  crosses its own mean, outside a band of ±BAND_FRACTION of the swing, at least
  MIN_CROSSINGS times (three full cycles), the swing (√2 times the error's RMS about its
  mean: a sine's amplitude, which the sensor's noise, 0.05 N, hardly moves, where the
  window's extremes at 1 ms are ±3σ of it) is above the noise floor
  (MIN_AMPLITUDE, or SETPOINT_FRACTION of the setpoint, whichever is larger), the later
  half of the window swings at least DECAY_FRACTION as much as the earlier half (a ringing
  that dies away, as after a corner, is not an oscillation: 0.75, from 0.6, since at Speed
  40 the tail of a corner's transient with the law's wander after it kept 0.63 of its
  swing, 4 ms seed 3), and the earlier half swings at
  least SUSTAINED_FRACTION as much as the later half (a ringing that began within the
  window has not been seen sustained: at Speed 40 the transient after a convex corner,
  ±0.8 N at 8 Hz and dying, filled the later half, 0.66 N of swing against the earlier
  half's 0.20, and was stopped as Unstable; a steady ringing swings alike in both halves,
  and one that grows, as past the critical gain, is stopped once it grows less than
  twofold in half a window: at the latest where the correction's bound holds it), and
  each half holds HALF_CROSSINGS of the crossings (at 4 ms the same transient began 45 %
  into the window, one crossing in its earlier half: a ringing of ±0.3 N at 5 Hz has three
  in each);
- intermittent contact: MAX_BREAKS bounces within BREAK_WINDOW (a contact made, pressed
  past 1.5 setpoints, and broken: force_loop.BOUNCE_PEAK; sliding off an edge is
  ContactLost's business).

On either it reports what it saw (the axis, the frequency and the swing); CompMove stops
the arm with STATUS Unstable.

The window holds hundreds of periods at a fast period (600 at 1 ms), and the test runs every
period: the window's sum and sum of squares are kept as they come, so that a window whose
swing is below the floor, nearly every one, is let go without a pass over it.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

WINDOW = 0.6  # s
MIN_PERIODS = 16
MIN_CROSSINGS = 6
BAND_FRACTION = 0.25
# N (N·m): half the swing must pass this, so that a ringing of ±0.3 N is caught whatever its
# phase against the samples (issue 23); the default law's own wander on Table 1(a) reaches
# ±0.245 N at 4 ms (it was ±0.35 N at 28 ms before the tracked normal was filtered) ...
MIN_AMPLITUDE = 0.28
SETPOINT_FRACTION = 0.056  # ... and this fraction of the axis's setpoint (0.28 N at 5 N)
# N·m: on a torque axis the floor is MIN_TORQUE_AMPLITUDE, the same margin over the sensor's
# noise as MIN_AMPLITUDE has over the force's (0.28 N against a 0.085 N RMS swing, 3.3×: mx's
# noise is 0.010 N·m std, Fig. 4a's settle at 4 ms). At MIN_AMPLITUDE no torque ringing was
# ever stopped: k44 = 5000 at 28 ms rang mx at ±0.07 N·m and the guard named fz, which rang
# with it; at 0.019 N·m (the force floor's share of the rating) fig4a.april's own k44 = 500
# was stopped at 4 ms for ±0.02 N·m at 39 Hz, a turn of ±0.04°.
MIN_TORQUE_AMPLITUDE = 0.045
DECAY_FRACTION = 0.75
SUSTAINED_FRACTION = 0.5  # the least swing of the window's earlier half, of its later half's
HALF_CROSSINGS = 2  # the least crossings in each half of the window
MAX_BREAKS = 3
BREAK_WINDOW = 2.0  # s


@dataclass(frozen=True)
class Oscillation:
    """What the guard saw: on which axis, how fast and how large."""

    axis: int  # 0..5, the force/torque component
    frequency: float  # Hz
    amplitude: float  # N or N·m, half the swing
    bouncing: bool  # contact made and broken, rather than a ringing in contact
    breaks: int = 0

    def describe(self, unit: str, name: str) -> str:
        if self.bouncing:
            return f"the contact was made and broken {self.breaks} times in {BREAK_WINDOW:g} s on {name}"
        return f"{name} oscillates at {self.frequency:.1f} Hz, ±{self.amplitude:.2f} {unit}"


class StabilityGuard:
    def __init__(self, axes: list[int], setpoint: list[float], period: float) -> None:
        self.axes = axes
        self.period = period
        self.length = max(MIN_PERIODS, int(round(WINDOW / period)))
        self.floor = [
            max(MIN_AMPLITUDE if a < 3 else MIN_TORQUE_AMPLITUDE, SETPOINT_FRACTION * abs(setpoint[a]))
            for a in axes
        ]
        self.history: list[deque[float]] = [deque(maxlen=self.length) for _ in axes]
        self.sums = [[0.0, 0.0] for _ in axes]  # Σe and Σe² over each window
        self.breaks: deque[float] = deque()
        self.time = 0.0

    def update(self, errors: list[float], contact_broke: bool) -> Oscillation | None:
        """One period: the error (setpoint − measured) of every axis of `axes`, and whether a
        contact broke this period. What was seen, or None."""
        self.time += self.period
        if contact_broke:
            self.breaks.append(self.time)
        while self.breaks and self.breaks[0] < self.time - BREAK_WINDOW:
            self.breaks.popleft()
        if len(self.breaks) >= MAX_BREAKS:
            return Oscillation(self.axes[0], len(self.breaks) / BREAK_WINDOW, 0.0, True, len(self.breaks))
        n = self.length
        for history, sums, axis, floor, e in zip(
            self.history, self.sums, self.axes, self.floor, errors, strict=True
        ):
            if len(history) == n:
                old = history[0]
                sums[0] -= old
                sums[1] -= old * old
            history.append(e)
            sums[0] += e
            sums[1] += e * e
            # oscillation() lets a window whose swing is under the floor go at once: the same
            # test on the kept sums (with room for their rounding), without the pass
            if len(history) == n and 2.0 * (sums[1] - sums[0] * sums[0] / n) / n >= 0.9 * floor * floor:
                seen = self.oscillation(list(history), floor)
                if seen is not None:
                    return Oscillation(axis, *seen, False)
        return None

    def oscillation(self, x: list[float], floor: float) -> tuple[float, float] | None:
        """(frequency Hz, amplitude) of a sustained oscillation in x, else None."""
        mean = sum(x) / len(x)
        half = len(x) // 2
        early, late = x[:half], x[half:]
        swing_early, swing_late = _rms_swing(early), _rms_swing(late)
        amplitude = _rms_swing(x)
        if amplitude < floor or swing_late < DECAY_FRACTION * swing_early:
            return None
        if swing_early < SUSTAINED_FRACTION * swing_late:  # it began within the window
            return None
        band = BAND_FRACTION * amplitude
        crossings, early_crossings, side = 0, 0, 0
        for k, v in enumerate(x):
            s = 1 if v > mean + band else -1 if v < mean - band else 0
            if s and s != side:
                crossings += side != 0
                side = s
            if k == half - 1:
                early_crossings = crossings
        if crossings < MIN_CROSSINGS or min(early_crossings, crossings - early_crossings) < HALF_CROSSINGS:
            return None
        return crossings / 2 / (len(x) * self.period), amplitude


def _rms_swing(x: list[float]) -> float:
    """√2 times the RMS of x about its mean: a sine's amplitude."""
    m = sum(x) / len(x)
    return (2.0 * sum((v - m) * (v - m) for v in x) / len(x)) ** 0.5
