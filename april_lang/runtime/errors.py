"""Failures raised below the VM (native modules, runtime, robot backend).

The VM turns them into APRIL runtime errors at the position of the library call
that failed, with the APRIL call chain. They carry no position themselves: the
runtime does not know the source.
"""

from __future__ import annotations


class RuntimeFault(Exception):
    """A library call failed: a runtime error (exit status 3)."""

    exit_status = 3

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


class SafetyStop(RuntimeFault):
    """A safety stop (OverForce, ContactLost, OutOfReach, JointLimit) with Tolerate(FALSE):
    the arm has been stopped and is still; the program halts (exit status 4)."""

    exit_status = 4

    def __init__(self, message: str, status: str):
        super().__init__(message)
        self.status = status  # the STATUS name, e.g. "OverForce"
