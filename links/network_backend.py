"""NetworkBackend: a robot on the network behind the RobotBackend protocol (sim/backend.py).

It composes three links, each in a file of its own: the arm over ABB's EGM (egm_link.py), the
wrist over ATI's Net F/T (netft_link.py) and, optionally, the gripper's IR and ultrasonic
sensors and its tool changer over the project's proximity protocol (proximity_link.py). What
the links carry is in the robot file (robot_file.py, docs/robots.md); the world model (the
cell's objects, solids, materials and tools) stays the workcell file's (--cell), built by sim/
as the simulator builds it but never stepped: nothing in it moves or is sensed.

Time is the arm's. The backend's tick is the EGM cycle (4 ms): ``step(dt)`` runs dt / cycle
cycles, each one the set-point of links/setpoints.py sent as the answer to the controller's
last feedback, then a wait for the controller's next feedback (its own clock: the messages
come every cycle). Readings after a step are that feedback's joints and the newest Net F/T
record. ``time()`` counts the cycles the runtime has stepped, on the controller's clock (its
sequence numbers): a runtime that fell behind the arm gets the feedback at once and catches up,
so that its streamed trajectories keep the arm's time (late, in link_health, says by how much).

The real-time contract (sim/backend.py): any link that fails raises LinkLost naming it;
a set-point that leaves more than a whole control period after its deadline (a cycle after the
feedback the runtime last had) raises Overrun: the runtime, not the arm, was late.
``restart()`` says a motion begins: the time since the last step was the program's (or the
REPL user's), while the arm held; the link resynchronises on the newest feedback without
counting what it skipped.
``link_health()`` gives the last closed control period's figures (as sim/paced.py gathers
them: its largest late, its summed work) with the packets lost or rejected on all links.

What a real arm may not give: the arm's inertia at the tip (effective_mass) is the PUMA's
URDF's for model = "puma560", else the robot file's stated figure (or none); the contact
stiffness bound is the robot's own wrist and servo in series for the PUMA (sim/puma560.py,
sim/sensors/force.py), else the runtime's default; the servo gain, the inertia window and the
object touched are not known over EGM (None: the runtime's stated defaults).

Real time: the thread that drives the arm asks for SCHED_FIFO where the system allows it, from
the connection on (sim/priority.py: its only thread, a watchdog against a runaway, asleep but
every 0.1 s), and the heap is collected once and frozen before anything moves (gc.freeze).

Nothing here imports the language; no thread of the links': between the backend's calls
nothing is received or sent.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from links.egm_link import EgmLink, Feedback
from links.netft_link import NetftLink
from links.proximity_codec import Reading
from links.proximity_link import ProximityLink
from links.robot_file import RobotFile
from links.setpoints import SetPoints
from sim.backend import (
    IR_NAMES,
    ArmModel,
    LinkFault,
    LinkHealth,
    Overrun,
    RobotBackend,
    Scene,
    ToolInfo,
)
from sim.priority import RealtimePriority
from sim.workcell import DEFAULT_CELL, Workcell, load_workcell

NO_HEALTH = LinkHealth(late=0.0, lost=0, work=0.0)
PRIORITY = 10  # SCHED_FIFO's, below april serve's: the controller's side first


class NetworkBackend(RobotBackend):
    """The arm of `robot` (a robot file) in the world of `cell` (a workcell file, path or
    Workcell; the lab cell if None), driven in control periods of `period` s."""

    def __init__(
        self,
        robot: RobotFile,
        cell: str | Path | Workcell | None = None,
        period: float = 0.028,
        on_period: Callable[[LinkHealth], None] | None = None,
    ):
        from sim.simcell import SimCell  # the world model: the workcell built, never stepped

        robot.cycles_per_period(period * 1000.0)  # ValueError when not whole cycles
        self.closed = False
        self.priority = RealtimePriority(PRIORITY)  # SCHED_FIFO where allowed (sim/priority.py)
        self.connected = False  # the controller has answered: a hold may be sent to it
        arm = robot.arm
        self.setpoints = SetPoints(arm.model, arm.velocity_limits, arm.acceleration_limits, arm.model.ready)
        self.q = arm.model.ready.copy()
        self.robot = robot
        self.period = period
        self.on_period = on_period  # told each control period's health as it closes (bench/realtime.py)
        self.cycle = robot.arm.cycle
        if not isinstance(cell, Workcell):  # its start pose and reach checked against this arm
            cell = load_workcell(DEFAULT_CELL if cell is None else cell, arm.model)
        self.world = SimCell(cell=cell)
        self.egm: EgmLink | None = None
        self.netft: NetftLink | None = None
        self.proximity: ProximityLink | None = None
        try:
            self.egm = EgmLink(robot.arm)
            feedback = self.egm.connect(robot.arm.connect_timeout)
            # a record may be as old as a control period, and no younger than the arm's own link
            # may be silent (the box streams at 1 kHz: at 4 ms that is a wide margin)
            max_age = max(period, robot.arm.lost_cycles * self.cycle)
            self.netft = NetftLink(robot.wrist, max_age)
            self.netft.start(robot.arm.connect_timeout)
            if robot.proximity is not None:
                self.proximity = ProximityLink(robot.proximity, max_age)
                self._equip_remote(self.world.equipped().name, robot.arm.connect_timeout)
        except BaseException:
            self.close()
            raise
        self.connected = True
        self.egm.drain(counting=False)  # (the other links took their time: the newest joints)
        feedback = self.egm.last or feedback
        self.q = feedback.q
        self.setpoints.hold(feedback.q)
        self.qd = np.zeros(6)
        self.cycles = feedback.cycles  # the runtime's steps on the controller's clock
        self.seen = feedback.cycles  # the controller's cycle of the joints read
        self.returned: float | None = None  # time.monotonic() the last step returned; None: resync
        self.answered = feedback.arrival  # when the feedback the last step returned with came
        self.health = NO_HEALTH
        self._open = self._late = self._work = 0.0  # the control period being gathered
        self._reading: tuple[int, Reading] | None = None  # (cycle, proximity reading) of this instant
        self.priority.motion_begins()  # (before anything moves: the program's tree out of the collections)

    # ---------------------------------------------------------- time
    def time(self) -> float:
        return self.cycles * self.cycle

    @property
    def tick(self) -> float:
        return self.cycle

    def restart(self) -> None:
        """A motion begins: the next step resynchronises (docstring above); the thread is
        real-time again if the runaway guard put it back, and what the program made since the
        last motion collected and frozen (sim/priority.py)."""
        self.priority.motion_begins()
        self.returned = None
        self._open = self._late = self._work = 0.0

    def step(self, dt: float) -> None:
        for _ in range(max(1, int(round(dt / self.cycle)))):
            self._one_cycle()

    def _one_cycle(self) -> None:
        """One EGM cycle of the runtime's: the set-point out as the answer to the newest
        feedback, then the controller's feedback of the cycle's end (at once when it has come
        already: the runtime is behind the arm's clock and catches up, its set-points late)."""
        egm, netft = self._links()
        called = time.monotonic()
        resync = self.returned is None
        work = 0.0 if self.returned is None else called - self.returned
        egm.drain(counting=not resync)
        newest = self._newest(egm)
        if resync:  # the time since the last step was the program's, the arm holding
            self.cycles = newest.cycles
        target = self.cycles + 1  # the cycle whose end this step waits for
        q, qd = self.setpoints.advance(self.cycle)
        egm.send(q, qd, due=target)
        # the set-point was due a cycle after the feedback the last step returned with came: the
        # runtime's own lateness (a controller that sends late, then a burst, is not the runtime's)
        late = 0.0 if resync else max(0.0, time.monotonic() - (self.answered + self.cycle))
        while newest.cycles < target:
            newest = egm.next_feedback(time.monotonic())
        netft.drain()
        self.answered = newest.arrival
        self.returned = time.monotonic()
        self.cycles = target
        previous, self.q = self.q, newest.q
        elapsed = (newest.cycles - self.seen) * self.cycle
        if elapsed > 0:
            self.qd = (self.q - previous) / elapsed
        self.seen = newest.cycles
        self._gather(late, work)
        if late > self.period:  # (the controller's own silence is the link's: LinkLost, above)
            self.restart()  # (the halt that follows starts afresh)
            raise Overrun(max(1, math.ceil(round(self.time() / self.period, 6))), late, self.period)

    @staticmethod
    def _newest(egm: EgmLink) -> Feedback:
        if egm.last is None:  # (connect gave one: the link has had feedback since)
            raise LinkFault("the EGM link has no feedback")
        return egm.last

    def _gather(self, late: float, work: float) -> None:
        """One cycle into its control period's figures; the period closed once whole."""
        self._open += self.cycle
        self._late, self._work = max(self._late, late), self._work + work
        if self._open < self.period - 0.5 * self.cycle:
            return
        self.health = LinkHealth(late=self._late, lost=self.lost(), work=self._work)
        self._open = self._late = self._work = 0.0
        if self.on_period is not None:
            self.on_period(self.health)

    def lost(self) -> int:
        """Packets lost or rejected so far, on all links."""
        links = (self.egm, self.netft, self.proximity)
        return sum(link.lost for link in links if link is not None)

    def missed_cycles(self) -> int:
        """Feedback messages the backend answered none of (it was busy past their cycle)."""
        return 0 if self.egm is None else self.egm.skipped

    def link_health(self) -> LinkHealth | None:
        return self.health

    def _links(self) -> tuple[EgmLink, NetftLink]:
        if self.closed or self.egm is None or self.netft is None:
            raise LinkFault("the robot's links are closed")
        return self.egm, self.netft

    # ---------------------------------------------------------- the arm
    def arm_model(self) -> ArmModel:
        return self.robot.arm.model

    def joint_positions(self) -> np.ndarray:
        return self.q.copy()

    def joint_velocities(self) -> np.ndarray:
        """From the last two feedbacks read, over the controller's cycles between them."""
        return self.qd.copy()

    def velocity_limits(self) -> np.ndarray:
        return self.robot.arm.velocity_limits.copy()

    def flange_pose(self) -> np.ndarray:
        return self.robot.arm.model.forward(self.q)

    # ---------------------------------------------------------- commands
    def command_joints(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        self.setpoints.command(q, qd)

    def command_cartesian_velocity(self, twist: np.ndarray) -> None:
        self.setpoints.command_twist(twist)

    def hold(self) -> None:
        """Hold the measured joints, and tell the controller at once (best effort: after a
        LinkLost the runtime steps no more, so the hold cannot wait for the next cycle)."""
        self.setpoints.hold(self.q)
        if self.egm is not None and self.connected and not self.closed:
            try:
                self.egm.send(self.q, np.zeros(6))
            except LinkFault:
                pass

    def close(self) -> None:
        """The arm told to hold where it is, the Net F/T stream stopped, the sockets closed.
        Without set-points the controller's comm timeout then ends the guided motion."""
        if self.closed:
            return
        self.hold()
        self.closed = True
        for link in (self.egm, self.netft, self.proximity):
            if link is not None:
                link.close()
        self.world.close()
        self.priority.close()

    # ---------------------------------------------------------- tools and mountings
    def tools(self) -> dict[str, ToolInfo]:
        return self.world.tools()

    def equip(self, name: str) -> ToolInfo:
        tool = self.world.equip(name)  # (ValueError for a tool the workcell has not)
        self._equip_remote(name)
        return tool

    def _equip_remote(self, name: str, timeout: float | None = None) -> None:
        """The gripper's changer, over the proximity link when there is one (without one the
        changer is the RAPID program's business: the load model changes here only)."""
        if self.proximity is None:
            return
        answer = self.proximity.equip(name, timeout)
        if not answer.ok:
            raise LinkFault(f"the robot's tool changer has no tool '{name}' (it holds '{answer.tool}')")

    def equipped(self) -> ToolInfo:
        return self.world.equipped()

    def sensor_frame(self) -> np.ndarray:
        return self.robot.wrist.mounting.copy()

    def gripper_frame(self) -> np.ndarray:
        return self.world.gripper_frame()

    def ir_frames(self) -> dict[str, np.ndarray]:
        return self.world.ir_frames()

    # ---------------------------------------------------------- sensors
    def read_force(self) -> np.ndarray:
        _, netft = self._links()
        return netft.wrench()

    def _proximity_reading(self) -> Reading:
        """The IR and ultrasound of this instant: one request per controller cycle."""
        if self.proximity is None:
            raise LinkFault(
                f"{self.robot.path} has no [proximity] address: the IR and ultrasonic sensors cannot be read"
            )
        if self._reading is None or self._reading[0] != self.cycles:
            self._reading = (self.cycles, self.proximity.read())
        return self._reading[1]

    def read_ir(self) -> np.ndarray:
        return np.asarray(self._proximity_reading().ir, dtype=float).copy()

    def read_ultrasound(self) -> float | None:
        return self._proximity_reading().ultrasound

    def ir_calibration(self, material: str) -> tuple[np.ndarray, np.ndarray]:
        return self.world.ir_calibration(material)

    def ir_materials(self) -> list[str]:
        return self.world.ir_materials()

    def ir_max_range(self) -> float:
        return self.world.ir_max_range()

    # ---------------------------------------------------------- world model
    def objects(self) -> dict[str, np.ndarray]:
        return self.world.objects()

    def scene(self) -> Scene | None:
        scene = self.world.scene()
        if self.robot.arm.model is self.world.arm_model():
            return scene
        # another arm: the cell's solids and the tool, not the PUMA's links
        return Scene([s for s in scene.shapes if s.parent in (-1, 6)])

    # ---------------------------------------------------------- optional
    def max_contact_stiffness(self) -> float | None:
        if self.robot.arm.model is self.world.arm_model():
            return self.world.max_contact_stiffness()
        return None

    def effective_mass(self, q: np.ndarray, direction: np.ndarray) -> float | None:
        if self.robot.arm.model is self.world.arm_model():
            return self.world.effective_mass(q, direction)
        return self.robot.arm.effective_mass


__all__ = ["IR_NAMES", "NetworkBackend"]
