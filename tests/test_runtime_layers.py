"""The runtime's rooms import one way (docs/architecture.md, The runtime): the Robot stands on the
Controller, the Controller on the settings and the over-force test, and the motions below are
given a Controller: none of them imports robot.py, not even for a type, and the Controller
imports none of them."""

from __future__ import annotations

import ast
from pathlib import Path

RUNTIME = Path(__file__).resolve().parents[1] / "april_lang" / "runtime"
MOTIONS = (
    "motions",
    "compmove",
    "force_loop",
    "landing",
    "stability",
    "link_stop",
    "orientation_follow",
    "rotational_advice",
)


def imported(module: str) -> set[str]:
    """The april_lang.runtime modules a runtime module names in any import, TYPE_CHECKING ones too."""
    tree = ast.parse((RUNTIME / f"{module}.py").read_text(encoding="utf-8"))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module == "april_lang.runtime":
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("april_lang.runtime."):
            names.add((node.module or "").removeprefix("april_lang.runtime.").split(".")[0])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("april_lang.runtime."):
                    names.add(alias.name.removeprefix("april_lang.runtime.").split(".")[0])
    return names


def test_no_runtime_module_but_the_entry_point_imports_the_robot() -> None:
    importers = sorted(
        path.stem
        for path in RUNTIME.glob("*.py")
        if path.stem not in ("robot", "__init__") and "robot" in imported(path.stem)
    )
    assert importers == []


def test_the_motions_are_given_a_controller() -> None:
    for module in MOTIONS:
        assert "controller" in imported(module), module


def test_the_controller_imports_no_motion_and_no_robot() -> None:
    below = {"controller", "settings", "over_force", "run_outputs"}
    for module in below:
        assert not imported(module) & (set(MOTIONS) | {"robot"}), module


def test_a_controller_s_name_set_on_the_robot_is_refused() -> None:
    """Setting robot.warning_sink (the Controller's since the split) changed nothing, silently:
    a test's warnings went to standard error and it failed on an empty list. Now it says where."""
    import pytest

    from april_lang.runtime.robot import Robot
    from sim.simcell import SimCell

    cell = SimCell(seed=1)
    try:
        robot = Robot(cell, period_ms=28, seed=1)
        with pytest.raises(AttributeError, match=r"set robot\.control\.warning_sink"):
            robot.warning_sink = print
        robot.contact_stiffness = 3.0  # the Robot's own: set as before
        robot.source_line = 7  # a read-through property with a setter: the Controller's
        assert robot.control.source_line == 7
        robot.close()
    finally:
        cell.close()
