"""The force side of a CompMove period: the law, the gain that fits the contact, the
surface's tangent, contact made and lost, and the stability guard.

A program that sets K (Robot.Gain) gets exactly the paper's law, ΔẊc = K·(Fd − Fc), and
the guard. A program that sets none gets the default law's K (and a program whose K has Und
entries gets the default law's on those axes):

- the gain that fits the contact: k on each translational axis with a non-zero setpoint is
  the loop model's advised gain (stability.advised_gain) for the contact's stiffness as
  estimated so far (contact_estimate.StiffnessEstimate: before the first touch the stiffest
  contact the arm can meet, so the approach is safe on anything).

Whoever set the gain, the nominal motion Ẋd of the translational contact axes is shaped for
the contact (the law itself untouched; `shaped`):
- a guarded approach: out of contact (before the first touch, and when the contact is lost)
  the motion along the surface goes no faster than the law's approach |K·Fd| (pace);
- the landing (landing.py): free space fast along the push, the last millimetres slow;
- a feed-forward of the surface's tangent: once in contact, the compliant axes also get the
  velocity that keeps the nominal motion on the surface's tangent plane, from the measured
  contact normal (damping.tangent_feedforward, the normal through NormalFilter), so that a
  slope does not have to be followed through a force error of ż/k;
- the corner preview (corner_preview.py): slower near a change of face seen ahead.

A rotational entry a program's K leaves Und, with a torque setpoint of 0, about an axis across
the push, is the orientation follow's (orientation_follow.py): the tool turned to the face's
normal, on the arm's pose rather than through the law (its K entry 0).

All are documented in docs/control.md, with what they measure.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from april_lang.runtime import (
    corner_preview,
    damping,
    landing,
    orientation_follow,
    rotational_advice,
    stability,
)
from april_lang.runtime.contact_estimate import TOUCH_FORCE, NormalFilter, StiffnessEstimate, SurfaceTracker
from april_lang.runtime.contact_thresholds import CONTACT_GONE, CONTACT_GONE_MIN, CONTACT_MADE
from april_lang.runtime.guard import Oscillation, StabilityGuard
from april_lang.runtime.values import AXES

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller

BOUNCE_PEAK = 1.5  # setpoints: a contact that broke after pressing this hard bounced
PREVIEW_EVERY = 0.004  # s: how often the corner preview looks ahead
PREVIEW_NOTED = 0.02  # the share of the speed the preview must take off to be noted in the trace
NORMAL_SMOOTHING = 5.0  # periods: the tracked normal's filter (contact_estimate.NormalFilter)
STIFFNESS_STEP = 0.02  # the scheduled gain is worked out again when the estimate moves 2 %
UNITS = ("N", "N", "N", "N·m", "N·m", "N·m")
GAIN_UNITS = ("(mm/s)/N",) * 3 + ("(deg/s)/(N·m)",) * 3
# The translational correction is bounded so that it grows the force on the contact (as
# stiff as estimated; before a touch, the stiffest the arm can meet) by at most this much
# in one period: the over-force check, which looks one period ahead, then stops a landing
# or a runaway gain within the rating.
LANDING_FORCE = 29.4  # N: half the sensor's rated 58.8 N


class ForceLoop:
    def __init__(
        self, robot: Controller, setpoint: np.ndarray, ref: np.ndarray, user: np.ndarray | None
    ) -> None:
        """`user`: the program's K (Robot.Gain), None for the default; an Und entry of it is the
        default law's (on the diagonal: the scheduled gain on a translational axis, K_TORQUE
        on a rotational one, where the setpoint is non-zero; off it, 0)."""
        self.robot = robot
        self.loop = stability.loop_parameters(robot)
        self.estimate = StiffnessEstimate(robot.max_contact_stiffness, robot.period_s)
        self.setpoint = setpoint
        defined = ~np.isnan(setpoint)
        pushing = np.nan_to_num(setpoint)
        default = np.diag(np.full(6, np.nan)) if user is None else user
        # the translational axes whose gain is the default law's: it follows the contact there,
        # and the tangent is fed forward on them
        self.auto = [i for i in range(3) if np.isnan(default[i, i]) and defined[i] and pushing[i] != 0.0]
        self.user = np.where(np.isnan(default), 0.0, default)
        for i in range(3, 6):
            if np.isnan(default[i, i]) and defined[i] and pushing[i] != 0.0:
                self.user[i, i] = damping.K_TORQUE
        self.stiffness_used = self.estimate.value
        self.k_force = stability.advised_gain(self.loop, self.stiffness_used)
        self.set_matrix(self.scheduled_matrix())
        self.compliant = damping.compliant_axes(self.matrix, setpoint).tolist()
        # the default law's orientation follow (orientation_follow.py): the rotational axes a
        # program's K leaves Und with a torque setpoint of 0, across the push, turn the tool to
        # the face's normal; they take no nominal motion toward the target's orientation
        push = pushing[:3] * np.array(self.compliant[:3])
        norm = float(np.linalg.norm(push))
        self.axis = (push / norm).tolist() if norm > 0.0 else None
        followed = orientation_follow.followed_axes(user, setpoint, self.axis)
        for i in followed:
            self.compliant[i] = True
        # the translational contact axes: compliant, with a non-zero setpoint. What shapes the
        # nominal motion (the guarded approach, the landing, the tangent feed-forward, the
        # corner preview) acts on them whoever set their gain: the law, K·(Fd − Fc), is the
        # program's own where it set K, and the default's where it did not
        self.shaped = [i for i in range(3) if defined[i] and pushing[i] != 0.0 and self.compliant[i]]
        self.fed = [i in self.shaped for i in range(3)]  # where the tangent feed-forward acts
        # the contact axes: compliant, with a defined non-zero setpoint; the unit push among
        # the translational ones is where the contact normal is looked for first
        contact = [i for i in range(6) if defined[i] and pushing[i] != 0.0 and self.compliant[i]]
        # (axis, |f| that makes the contact, |f| under which it is gone, |Fd|)
        self.contact_rows = [
            (i, need, max(CONTACT_GONE * abs(pushing[i]), CONTACT_GONE_MIN), need / CONTACT_MADE)
            for i, need in ((i, CONTACT_MADE * abs(pushing[i])) for i in contact)
        ]
        self.axis_array = np.array(self.axis) if self.axis is not None else None
        self.touch_force = TOUCH_FORCE * norm
        self.surface = SurfaceTracker(robot.period_s) if self.axis is not None else None
        self.normal_filter = NormalFilter(NORMAL_SMOOTHING * robot.period_s, robot.period_s)
        self.ref = ref  # the compliance frame relative to the flange (4×4, mm)
        self.ref_rotation, self.ref_position = ref[:3, :3], ref[:3, 3]
        watched = [i for i in range(6) if defined[i] and self.compliant[i] and i not in followed]
        self.guard = StabilityGuard(watched, pushing.tolist(), robot.period_s)
        self.watched = watched
        self.touching = False
        self.contact_made = False
        self.episode_peak = 0.0  # the largest |f|/|Fd| of the contact now held
        self.warned = False
        self.approach_cap = self.speed_bound(self.estimate.value)
        # the default law's landing (landing.py): free space fast, the last millimetres slow
        self.landing: landing.Landing | None = None
        if self.shaped and self.axis_array is not None:
            push = robot.backend.flange_pose()[:3, :3] @ self.ref_rotation @ self.axis_array
            self.landing = landing.plan(robot, push, robot.period_s, stability.TWIST_FILTER_TIME)
        self.landing_speed = 0.0  # mm/s along the push this period, on top of the law's approach
        # the default law's corner preview (corner_preview.py): slow near a change of face
        self.preview: corner_preview.CornerPreview | None = None
        if self.shaped and self.axis_array is not None:
            self.preview = corner_preview.plan(
                robot.approach.solids,
                np.asarray(robot.backend.equipped().tip)[:, 3],
                landing.time_constant(robot.period_s, stability.TWIST_FILTER_TIME),
            )
        self.normal_world: list[float] | None = None  # the face the tool is on, as last seen
        # the preview looks again every PREVIEW_EVERY s (every period at 4 ms and slower): its
        # bound moves on the scale of τ, 80 ms and more, and a look costs a few numpy calls
        self.preview_every = max(1, int(round(PREVIEW_EVERY / robot.period_s)))
        self.preview_count, self.preview_limit = 0, math.inf
        self.preview_holding = False  # the preview holds the speed down (the trace's note says when)
        self.preview_least = math.inf  # mm/s: the least it held the speed to since it began
        self.follow: orientation_follow.OrientationFollow | None = None
        if self.axis is not None:
            self.follow = orientation_follow.plan(
                robot, followed, self.axis, ref, self.loop, NORMAL_SMOOTHING * robot.period_s
            )

    def speed_bound(self, stiffness: float) -> float:
        """mm/s: the correction that grows the force by LANDING_FORCE in one period."""
        return min(damping.MAX_CORR_V, LANDING_FORCE / (stiffness * self.robot.period_s))

    def scheduled_matrix(self) -> np.ndarray:
        """K with the default law's entries at the gain of now."""
        k = self.user.copy()
        for i in self.auto:
            k[i, i] = self.k_force
        return k

    def set_matrix(self, matrix: np.ndarray) -> None:
        self.matrix = matrix
        self.law, self.setpoint0 = damping.masked(matrix, self.setpoint)
        self.setpoint0_list = self.setpoint0.tolist()  # floats for the law's error and the guard
        # mm/s: the law's own approach out of contact, |K·Fd| on the translational axes
        self.law_approach = float(np.linalg.norm((self.law @ self.setpoint0)[:3]))

    # ---------------------------------------------------------------- each period

    def correction(self, fc: list[float]) -> list[float]:
        """The paper's law, ΔẊc = K·(Fd − Fc), with the gain of now; its translational part no
        faster than approach_cap."""
        dx = damping.force_correction(self.law, self.setpoint0_list, fc)
        v = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) ** 0.5
        if v > self.approach_cap:
            s = self.approach_cap / v
            dx[0], dx[1], dx[2] = dx[0] * s, dx[1] * s, dx[2] * s
        return dx

    def contact(self, fc: list[float]) -> tuple[bool, bool]:
        """(touching now, the contact bounced off this period), from the contact axes'
        forces: made at CONTACT_MADE of the setpoint, gone when every one is under
        CONTACT_GONE of it. A break counts as a bounce when the contact it ends pressed past
        BOUNCE_PEAK setpoints (an impact), not when the tool slid off a surface's edge."""
        made, gone, peak = False, True, None
        for i, need, low, size in self.contact_rows:  # any, all and max of the rows, in one pass
            f = abs(fc[i])
            made = made or f >= need
            gone = gone and f < low
            ratio = f / size
            peak = ratio if peak is None or ratio > peak else peak  # as max() keeps its first largest
        peak = 0.0 if peak is None else peak
        broke = self.touching and gone and self.episode_peak >= BOUNCE_PEAK
        if made and not self.contact_made and not self.warned:  # the first touch
            self.warned = True
            note = self.gain_note()
            if note:
                self.robot.warn(note)
        if made:
            self.touching = self.contact_made = True
        elif gone:
            self.touching = False
        self.episode_peak = max(self.episode_peak, peak) if self.touching else 0.0
        return self.touching, broke

    def observe(
        self, fc: list[float], flange: np.ndarray, rows: list[list[float]], nominal: list[float]
    ) -> list[float]:
        """Learn from this period's wrench (compliance frame) and flange pose (4×4, m; `rows`
        its rows as lists): the normal, the stiffness, and with them the scheduled gain. The
        feed-forward velocity of the default law (compliance frame, mm/s), zeros otherwise."""
        rf = flange[:3, :3]
        rotation = rf @ self.ref_rotation  # the compliance frame in the world
        x, y, z = (rf @ self.ref_position).tolist()  # its origin, world, mm:
        position = [x + rows[0][3] / 1e-3, y + rows[1][3] / 1e-3, z + rows[2][3] / 1e-3]
        f = fc[:3]
        normal = None
        pressing = self.axis is not None and f[0] * f[0] + f[1] * f[1] + f[2] * f[2] >= self.touch_force**2
        axis_world = (rotation @ self.axis_array).tolist() if pressing else None
        if pressing and self.surface is not None:
            assert axis_world is not None
            seen = self.surface.update(
                (rotation @ np.array(f)).tolist(),
                (rotation @ np.array(nominal[:3])).tolist(),
                axis_world,
                position,
                self.robot.period_s,
                self.estimate.value if self.estimate.known else None,
            )
            seen = self.normal_filter.update(seen)
            normal = None if seen is None else (rotation.T @ np.array(seen)).tolist()
            self.normal_world = seen
        elif self.surface is not None:
            self.surface.reset()
            self.normal_filter.update(None)
        if pressing:  # the depth along the normal, or along the push until the normal is known
            assert self.axis is not None and axis_world is not None
            toward = normal if normal is not None else self.axis
            along = (rotation @ np.array(normal)).tolist() if normal is not None else axis_world
            force = toward[0] * f[0] + toward[1] * f[1] + toward[2] * f[2]
            self.estimate.update(position, along, force, True)
        else:
            self.estimate.update([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0, False)
        if self.estimate.known:
            self.follow_stiffness()
        if self.landing_speed > 0.0:  # out of contact, the gap still open (pace)
            assert self.axis is not None
            w = self.landing_speed
            out = [w * self.axis[0], w * self.axis[1], w * self.axis[2], 0.0, 0.0, 0.0]
        elif not self.shaped or normal is None or not self.touching:
            out = [0.0] * 6
        else:
            out = damping.tangent_feedforward(nominal, normal, self.fed)
        if self.follow is not None:
            turn = self.follow.rate(flange, rotation, f, self.touching)
            out = [a + b for a, b in zip(out, turn, strict=True)]
        return out

    def pace(self, nominal: list[float], flange: np.ndarray) -> list[float]:
        """The nominal motion shaped for the contact, with the flange at `flange` (4×4, m). In
        contact: no faster than the corner preview allows (govern). Out of contact (before the
        first touch, and after the contact is lost, as past a convex corner a rigid surface
        falls away from the tool faster than the approach), the guarded approach: the motion
        along the free axes no faster than the law's own approach |K·Fd|, so that a tool
        started above a surface lands near where it started, and one that lost the surface
        finds it again near where it lost it; and the landing's speed along the push
        (landing.py) worked out for observe to feed forward."""
        self.landing_speed = 0.0
        if self.touching and self.preview is not None:
            return self.govern(nominal, flange)
        if not self.shaped or self.touching or self.axis is None:
            return nominal
        approach = min(self.law_approach, self.approach_cap)
        if self.landing is not None:  # along the push only: the free axes keep the law's approach
            self.landing_speed = self.landing.extra_speed(flange, approach)
        v = (nominal[0] ** 2 + nominal[1] ** 2 + nominal[2] ** 2) ** 0.5
        if v <= approach:
            return nominal
        s = approach / v
        return [nominal[0] * s, nominal[1] * s, nominal[2] * s, *nominal[3:]]

    def govern(self, nominal: list[float], flange: np.ndarray) -> list[float]:
        """In contact, the nominal motion no faster than the corner preview allows."""
        assert self.preview is not None and self.axis_array is not None
        speed = (nominal[0] ** 2 + nominal[1] ** 2 + nominal[2] ** 2) ** 0.5
        if speed == 0.0:
            return nominal
        self.preview_count -= 1
        if self.preview_count <= 0:  # every PREVIEW_EVERY of the preview's periods
            self.preview_count = self.preview_every
            rotation = flange[:3, :3] @ self.ref_rotation
            normal = self.normal_world
            if normal is None:
                normal = (rotation @ self.axis_array).tolist()
            direction = (rotation @ np.array(nominal[:3])).tolist()
            approach = min(self.law_approach, self.approach_cap)
            self.preview_limit = self.preview.speed_limit(flange, normal, direction, speed, approach)
        limit = self.preview_limit
        self.note_preview(limit, speed)
        if limit >= speed:
            return nominal
        s = limit / speed
        return [v * s for v in nominal]

    def note_preview(self, limit: float, speed: float) -> None:
        """The trace's note on the row where the corner preview begins holding the speed below
        the motion's (by more than PREVIEW_NOTED) and on the row where it lets it go."""
        trace = self.robot.trace
        if self.preview_holding:
            self.preview_least = min(self.preview_least, limit)
        if not self.preview_holding and limit < speed * (1.0 - PREVIEW_NOTED):
            self.preview_holding, self.preview_least = True, limit
            if trace is not None:
                trace.note(f"corner preview: {limit:.1f} mm/s of {speed:.1f} (a change of face ahead)")
        elif self.preview_holding and limit >= speed:
            self.preview_holding = False
            if trace is not None:
                trace.note(f"corner preview: {speed:.1f} mm/s again (held down to {self.preview_least:.1f})")

    def follow_stiffness(self) -> None:
        """The scheduled gain and the correction's bound for the estimate (the gain worked out
        again past STIFFNESS_STEP)."""
        s = self.estimate.value
        self.approach_cap = self.speed_bound(s)
        if self.auto and abs(math.log(s / self.stiffness_used)) > STIFFNESS_STEP:
            self.stiffness_used = s
            self.k_force = stability.advised_gain(self.loop, s)
            self.set_matrix(self.scheduled_matrix())

    def gain_note(self) -> str:
        """On a program's own K: which entry is past the loop's limit for the contact (as
        estimated, else the stiffest the arm can meet), and what to use; "" when none is."""
        s = self.estimate.value
        translational = [i for i, _, _, _ in self.contact_rows if i < 3 and i not in self.auto]
        rotational = [i for i in self.watched if i >= 3 and self.matrix[i, i] > 0.0]  # about ref's axes
        for i in translational + rotational:
            limit = self.critical_gain(i, s)
            if self.matrix[i, i] > limit:
                period = self.robot.period_s * 1000
                return (
                    f"K({AXES[i]},{AXES[i]}) = {self.matrix[i, i]:g} {GAIN_UNITS[i]} is past the stable "
                    f"limit {limit:.3g} for this contact (about {s:.3g} N/mm at a {period:g} ms period): "
                    f"use {self.advised_gain(i, s):.3g} (StableGain({AXES[i]}))"
                )
        return ""

    # the loop model's gains on axis i for a contact of s N/mm; on a rotational axis about the
    # compliance frame's axis (rotational_advice.py: the same loop, the contact at the tool end's radius)
    def critical_gain(self, i: int, s: float) -> float:
        if i < 3:
            return stability.critical_gain(self.loop, s)
        return rotational_advice.critical_gain(self.robot, self.ref, i, s)

    def advised_gain(self, i: int, s: float) -> float:
        if i < 3:
            return stability.advised_gain(self.loop, s)
        return rotational_advice.advised_gain(self.robot, self.ref, i, s)

    def watch(self, measured: list[float], broke: bool) -> Oscillation | None:
        """The stability guard's period: the errors of the watched axes, from the wrench as
        measured (compliance frame, the load's inertia in it)."""
        if not self.contact_made:
            return None
        setpoint = self.setpoint0_list
        return self.guard.update([setpoint[i] - measured[i] for i in self.watched], broke)

    # ---------------------------------------------------------------- reports

    def unstable_message(self, seen: Oscillation) -> str:
        """The Unstable stop's message: what was seen, the gain entry that did it, the contact,
        and the gain to use."""
        a = seen.axis
        column = np.abs(self.matrix[:, a])
        row = a if self.matrix[a, a] != 0.0 else int(np.argmax(column))
        entry = f"K({AXES[row]},{AXES[a]}) = {self.matrix[row, a]:g}"
        said = seen.describe(UNITS[a], f"f{AXES[a].lower()}" if a < 3 else f"m{AXES[a][1:].lower()}")
        s = self.estimate.value
        advice = (
            f"the contact is about {s:.3g} N/mm, on which the loop allows K({AXES[a]},{AXES[a]}) "
            f"< {self.critical_gain(a, s):.3g} at a {self.robot.period_s * 1000:g} ms period: use "
            f"{self.advised_gain(a, s):.3g} (StableGain({AXES[a]}))"
        )
        return f"{said} with {entry}; {advice}"
