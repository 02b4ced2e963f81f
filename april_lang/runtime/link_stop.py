"""The stop on a link fault: a real-time backend broke its contract with the runtime.

A backend that runs in real time (sim/paced.py; a robot over a network link) raises
sim.backend.LinkFault from any call: Overrun when a control period finished more than a whole
period late, LinkLost when a link to the arm or a sensor failed. The Robot's public entry
points (its motions and its sensor reads) catch it and call ``stop``:

* LinkLost: the arm may no longer take a command. It is told to hold once, best effort (a
  second fault is swallowed), and nothing steps any more; the trace's last row, the last
  period the link served, gets the status and the message.
* Overrun: the link still works. The arm is halted as after any safety stop (hold, trace rows
  until it is still, the last one marked).

Either way the run ends as a safety stop (SafetyStop with the fault's STATUS, exit 4) whatever
Tolerate says: a program cannot go on once the real-time contract is broken (docs/realtime.md).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NoReturn

from april_lang.runtime.errors import SafetyStop
from april_lang.runtime.values import Status
from sim.backend import LinkFault

if TYPE_CHECKING:
    from april_lang.runtime.controller import Controller


def status_of(fault: LinkFault) -> Status:
    """The fault's STATUS: Overrun or LinkLost (a LinkFault of another kind is a lost link)."""
    return Status.Overrun if fault.status == Status.Overrun.name else Status.LinkLost


def stop(control: Controller, fault: LinkFault, outside: str = "") -> NoReturn:
    """Stop the arm for `fault`, mark the trace, set Status() and raise SafetyStop. `outside`:
    what was running when no motion was (the tare, a sensor read), for the message."""
    status = status_of(fault)
    name = control.motion.name
    during = f" during {name}" if name != "Idle" else (f" during {outside}" if outside else "")
    message = f"{status.name}: {fault.message}{during}"
    if status == Status.Overrun:
        halt(control, name if name != "Idle" else (outside or "Hold"), status)
    else:
        hold_once(control)
        if control.trace is not None and name != "Idle":
            control.trace.mark_status(status.name)
    if control.trace is not None:
        control.trace.mark_stop(message)
    control.last_status = status
    control.motion = control.idle()
    control.prev_force = control.prev_raw = None
    control.flush()
    raise SafetyStop(message, status.name)


def halt(control: Controller, name: str, status: Status) -> None:
    """Hold the arm and step until it is still, as a safety stop does (its rows in the trace,
    named `name`, the last marked); a fault on the way leaves it at one hold."""
    try:
        control.halt(name, status.name, row_written=False)
    except LinkFault:
        hold_once(control)


def hold_once(control: Controller) -> None:
    """Tell the arm to hold, best effort: the link may be gone."""
    try:
        control.backend.hold()
    except LinkFault:
        pass
