"""The wrist force/torque sensor of the paper (section 2.2): a Malta cross.

A hub (tool side) joined to a rim (flange side) by four radial beams at 0°, 90°,
180° and 270° about the sensor's +Z. Six pairs of strain gauges, one gauge on
each side of a beam, each pair a Wheatstone half-bridge, measure the bending of
three beams out of the plane (pairs 1-3) and of three beams in the plane
(pairs 4-6). A wrench at the hub W = (fx, fy, fz, mx, my, mz) bends the beams;
the amplified bridge signals are

    S = G · B · W          (volts at the A/D input; B beam loads, G amplifier gains)

and the sensor reports F = K · S with the calibration matrix K = (G · B)⁻¹.
The signal chain per read: gauge and amplifier noise on S, a 12-bit bipolar
A/D (rounding, and clipping at its rails), K · S, and the reading clipped to
the rated maxima. See docs/sensors.md for the numbers.

Statics of the cross (beam i along the unit radial u, tangent t = z × u, the
beams transferring load to the rim at radius R; flexures at the rim release the
beams' axial load, so a force in the plane is carried in bending by the two
beams across it):

    out-of-plane load  V = fz/4 − (m · t)/(2R)
    in-plane load      T = (f · t)/2 + mz/(4R)
    axial load         A = (f · u)/2   (seen only through the bridge's imbalance)

A real gauge pair is slightly misaligned (angle δ about the beam axis, so it
picks up sin δ of the other bending plane) and its two gauges are not quite
matched (a fraction of the axial load leaks into the bridge): that is the
cross-coupling that makes an experimentally obtained K a full matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

RATED = np.array([58.8, 58.8, 58.8, 3.92, 3.92, 1.96])  # N, N·m: 6 kg, 6 kg, 6 kg, 40, 40, 20 kg·cm
PAPER_MAX_ERROR = np.array([0.196, 0.196, 0.196, 0.0098, 0.0098, 0.0098])  # 20 g, 100 g·cm

BEAM_RADIUS = 0.040  # m, where the beams hand their load to the rim

# The cross's own compliance along its +Z, the direction the tool presses in: four AlMg5
# beams (E = 70 GPa) of length 20 mm, width 6 mm, thickness 2 mm, each guided at both
# ends (hub and rim stay parallel), so k = 4 · 12·E·I / L³ with I = b·h³/12 = 1.7e6 N/m.
# The same beams strain 5.3e-4 at the rated 58.8 N (M = F·L/8 per beam at the root):
# a usual working strain for foil gauges. See docs/workcell.md.
BEAM_MODULUS = 70e9  # Pa, AlMg5
BEAM_LENGTH, BEAM_WIDTH, BEAM_THICKNESS = 0.020, 0.006, 0.002  # m
SENSOR_STIFFNESS = 4 * 12 * BEAM_MODULUS * (BEAM_WIDTH * BEAM_THICKNESS**3 / 12) / BEAM_LENGTH**3  # N/m


@dataclass(frozen=True)
class GaugePair:
    """One half-bridge: the beam it sits on, the plane of bending it measures, its imperfections."""

    beam_deg: float  # beam direction about the sensor's +Z
    plane: str  # "out" (bending out of the XY plane, by fz, mx, my) or "in" (by fx, fy, mz)
    misalignment_deg: float  # rotation of the gauge pair about the beam axis
    axial_leak: float  # fraction of the beam's axial load the bridge does not cancel


GAUGES: tuple[GaugePair, ...] = (
    GaugePair(0.0, "out", 1.5, 0.020),
    GaugePair(90.0, "out", -1.0, -0.015),
    GaugePair(180.0, "out", 0.8, 0.010),
    GaugePair(90.0, "in", -1.2, 0.025),
    GaugePair(180.0, "in", 1.0, -0.020),
    GaugePair(270.0, "in", 0.7, 0.015),
)

ADC_BITS = 12
ADC_FULL_SCALE = 5.0  # V: the converter reads −5 V .. +5 V
ADC_LSB = 2 * ADC_FULL_SCALE / 2**ADC_BITS  # V per count
ADC_MIN, ADC_MAX = -(2 ** (ADC_BITS - 1)), 2 ** (ADC_BITS - 1) - 1
# Each amplifier's gain puts the channel's worst rated load (every component at its
# rated maximum, with the signs that add up on that channel) at this fraction of the
# A/D full scale: no channel clips inside the rated box, so a component beyond its
# rating still reconstructs beyond it and reads the rated value after the final clip.
RATED_FRACTION_OF_FULL_SCALE = 0.9
GAUGE_NOISE_COUNTS = 0.25  # rms noise of each bridge + amplifier, in A/D counts (0.61 mV)
# The gauge noise is drawn for this many reads at once: the same numbers, in the same order,
# as one draw of six per read (the generator fills an array value by value), at a fraction
# of the cost of a call per read.
NOISE_BLOCK = 256


def beam_loads(gauges: tuple[GaugePair, ...] = GAUGES, radius: float = BEAM_RADIUS) -> np.ndarray:
    """B (6×6): the load on each gauge pair's beam in its bending plane per unit wrench (N/N, N/(N·m))."""
    rows = []
    for g in gauges:
        a = np.radians(g.beam_deg)
        u = np.array([np.cos(a), np.sin(a), 0.0])
        t = np.array([-np.sin(a), np.cos(a), 0.0])
        out_of_plane = np.concatenate([[0.0, 0.0, 0.25], -t / (2 * radius)])
        in_plane = np.concatenate([t / 2, [0.0, 0.0, 1.0 / (4 * radius)]])
        axial = np.concatenate([u / 2, np.zeros(3)])
        main, other = (out_of_plane, in_plane) if g.plane == "out" else (in_plane, out_of_plane)
        d = np.radians(g.misalignment_deg)
        rows.append(np.cos(d) * main + np.sin(d) * other + g.axial_leak * axial)
    return np.array(rows)


def amplifier_gains(b: np.ndarray) -> np.ndarray:
    """G (6,): volts at the A/D per newton of beam load, sized to the rated maxima."""
    worst_rated_load = np.abs(b) @ RATED
    return RATED_FRACTION_OF_FULL_SCALE * ADC_FULL_SCALE / worst_rated_load


BEAM_LOADS = beam_loads()
SIGNAL_MATRIX = amplifier_gains(BEAM_LOADS)[:, None] * BEAM_LOADS  # S = SIGNAL_MATRIX · W, V
CALIBRATION_MATRIX = np.linalg.inv(SIGNAL_MATRIX)  # K: F = K · S, N/V and N·m/V


class ForceTorqueSensor:
    """The Malta-cross wrist sensor: true wrench in, the A/D-limited reading F = K·S out.

    true_wrench and the reading are (fx, fy, fz, mx, my, mz) in the sensor frame, N and N·m,
    as the load acts on the sensor (pressing along +Z gives fz > 0).

    Saturation: a channel whose signal passes an A/D rail reads the rail, and each
    component of K·S is then clipped to ±RATED. A component loaded beyond its rating, the
    others within theirs, reads exactly ±RATED with its sign; with several overloaded, at
    least one reads ±RATED. The other components of a reading in which a channel passed a
    rail are unreliable, as on the real sensor (``saturated`` says so).
    """

    def __init__(self, rng: np.random.Generator, *, noise: bool = True) -> None:
        self._rng = rng
        self._noise_volts = GAUGE_NOISE_COUNTS * ADC_LSB if noise else 0.0
        self._noise_counts = self._noise_volts / ADC_LSB
        self.K = CALIBRATION_MATRIX
        self.rated = RATED
        self._counts_per_newton = SIGNAL_MATRIX / ADC_LSB  # W -> A/D counts, before rounding
        self._k_per_count = CALIBRATION_MATRIX * ADC_LSB  # counts -> W
        self._counts = np.zeros(6)
        self.saturated = False  # was a channel's signal beyond an A/D rail in the last read?
        self._noise_block = np.zeros((NOISE_BLOCK, 6))  # the gauge noise of the reads to come ...
        self._next_noise = NOISE_BLOCK  # ... from this row on (none drawn yet)
        # counts: while no channel reads more than this (either sign), no component of K·S can
        # pass its rating (|K·c|ᵢ ≤ Σⱼ|Kᵢⱼ|·max|c|, a hair short for the sum's roundings), and
        # the final clip is left out: it would return K·S as it is
        self._unclipped = float((RATED / np.abs(self._k_per_count).sum(axis=1)).min()) * (1.0 - 1e-9)

    @property
    def last_counts(self) -> np.ndarray:
        """The A/D output (6,) of the last read, integer counts in −2048 .. 2047."""
        return self._counts.astype(np.int64)

    def signals(self, true_wrench: np.ndarray) -> np.ndarray:
        """S (6,): the noise-free amplified bridge signals, V, before the A/D."""
        return SIGNAL_MATRIX @ np.asarray(true_wrench, dtype=float)

    def _gauge_noise(self) -> np.ndarray:
        """This read's noise on the six channels, counts: normal(0, σ, 6), taken from a block
        drawn NOISE_BLOCK reads at a time (loc + scale·z, as one call per read would give)."""
        counts = self._noise_row().copy()
        self._next_noise += 1
        return counts

    def _noise_row(self) -> np.ndarray:
        """The noise block's row of this read (a view; the caller moves _next_noise on)."""
        if self._next_noise == NOISE_BLOCK:
            self._noise_block = self._rng.normal(0.0, self._noise_counts, (NOISE_BLOCK, 6))
            self._next_noise = 0
        return self._noise_block[self._next_noise]

    def read(self, true_wrench: np.ndarray) -> np.ndarray:
        """One sample: the reading (6,) for the wrench acting now."""
        counts = self._counts_per_newton.dot(true_wrench)  # (dot: matmul's BLAS call, less wrapping)
        counts += self._noise_row()  # signal + noise: the same sum as noise + signal
        self._next_noise += 1
        np.rint(counts, out=counts)
        channels = counts.tolist()  # (min and max of six plain floats: cheaper than numpy's)
        most, least = max(channels), min(channels)
        self.saturated = most > ADC_MAX or least < ADC_MIN
        if self.saturated:
            counts = np.clip(counts, ADC_MIN, ADC_MAX)
        self._counts = counts
        reading = self._k_per_count.dot(counts)
        if most <= self._unclipped and least >= -self._unclipped:  # nearly always: nothing to clip
            return reading
        return np.minimum(np.maximum(reading, -RATED), RATED)  # np.clip, cheaper
