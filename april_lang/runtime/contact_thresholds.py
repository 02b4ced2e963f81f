"""When a force motion's contact counts as made and as lost: the force loop's thresholds
(force_loop.py), which the figures of a run (figures.py: cmK_contact_losses) read from the trace
with the same numbers. A module of constants, so that reading a trace needs no numpy."""

from __future__ import annotations

CONTACT_MADE = 0.5  # contact is made when |f| reaches half the setpoint on a setpoint axis
CONTACT_GONE = 0.2  # ... and lost when every such |f| stays below a fifth of it (or 0.5 N)
CONTACT_GONE_MIN = 0.5  # N (N·m)
