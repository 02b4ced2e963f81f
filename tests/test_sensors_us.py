"""The ultrasonic range finder model: dead zone, range, resolution, blanking, incidence."""

import numpy as np
import pybullet as p
import pytest

from sim.sensors.ultrasound import DEAD_ZONE, MAX_RANGE, Ultrasound


@pytest.fixture(scope="module")
def client():
    c = p.connect(p.DIRECT)
    yield c
    p.disconnect(c)


@pytest.fixture
def boxes(client):
    """Add boxes to the shared world; they are removed after the test."""
    made = []

    def add(centre, half, tilt_deg: float = 0.0):
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        orn = p.getQuaternionFromEuler([np.radians(tilt_deg), 0.0, 0.0])
        body = p.createMultiBody(0.0, shape, basePosition=centre, baseOrientation=orn, physicsClientId=client)
        made.append(body)

    yield add
    for body in made:
        p.removeBody(body, physicsClientId=client)


def floor(boxes, tilt_deg: float = 0.0) -> None:
    """A 4 m slab whose top face passes through the origin."""
    a = np.radians(tilt_deg)
    boxes([0.0, 0.05 * np.sin(a), -0.05 * np.cos(a)], [2.0, 2.0, 0.05], tilt_deg)


def looking_down(height: float, x: float = 0.0) -> np.ndarray:
    pose = np.diag([1.0, -1.0, -1.0, 1.0])
    pose[:3, 3] = [x, 0.0, height]
    return pose


def sensor(seed: int = 0, noise: bool = True) -> Ultrasound:
    return Ultrasound(np.random.default_rng(seed), noise=noise)


@pytest.mark.parametrize("height", [0.05, 0.20, 0.29])
def test_dead_zone_reads_no_echo(client, boxes, height):
    floor(boxes)
    us = sensor(1)
    assert all(us.sample(client, looking_down(height)) is None for _ in range(20))


@pytest.mark.parametrize("height", [0.32, 0.50, 1.00, 1.50, 1.75])
def test_in_range_reads_the_distance(client, boxes, height):
    floor(boxes)
    us = sensor(2)
    ranges = np.array([us.sample(client, looking_down(height)) for _ in range(50)])
    assert np.abs(ranges - height).max() < 0.005
    assert abs(ranges.mean() - height) < 0.001


@pytest.mark.parametrize("height", [1.85, 2.5])
def test_beyond_the_range_reads_no_echo(client, boxes, height):
    floor(boxes)
    us = sensor(3)
    assert all(us.sample(client, looking_down(height)) is None for _ in range(20))


def test_nothing_in_front_reads_no_echo(client, boxes):
    floor(boxes)
    up = np.eye(4)
    up[2, 3] = 0.5
    assert sensor(4).sample(client, up) is None


def test_range_limits_are_the_papers():
    assert (DEAD_ZONE, MAX_RANGE) == (0.30, 1.80)


def test_readings_are_millimetre_steps_with_small_noise(client, boxes):
    floor(boxes)
    us = sensor(5)
    ranges = np.array([us.sample(client, looking_down(0.8003)) for _ in range(400)])
    mm = ranges * 1000.0
    np.testing.assert_allclose(mm, np.rint(mm), atol=1e-9)
    assert 0.0005 < ranges.std() < 0.002
    assert len(np.unique(ranges)) >= 3


def test_a_near_object_masks_only_the_beam_it_covers(client, boxes):
    floor(boxes)
    boxes([0.0, 0.0, 0.60], [0.01, 0.01, 0.01])  # a 20 mm target 0.19 m ahead: in the dead zone
    us = sensor(6, noise=False)
    # its echo is blanked, the floor is heard around it
    assert us.sample(client, looking_down(0.8)) == pytest.approx(0.8 / np.cos(np.radians(5.0)), abs=0.001)
    boxes([0.0, 0.0, 0.55], [0.5, 0.5, 0.01])  # a wide one hides the floor altogether
    assert us.sample(client, looking_down(0.8)) is None


def test_the_nearest_echo_in_the_beam_wins(client, boxes):
    floor(boxes)
    boxes([0.0, 0.0, 0.35], [0.01, 0.01, 0.05])  # a post on the axis, its top 0.4 m up
    us = sensor(7, noise=False)
    assert us.sample(client, looking_down(1.0)) == pytest.approx(0.6, abs=0.001)


@pytest.mark.parametrize(("tilt", "echo"), [(0.0, True), (20.0, True), (40.0, True), (55.0, False)])
def test_a_steeply_tilted_smooth_surface_sends_the_pulse_away(client, boxes, tilt, echo):
    floor(boxes, tilt)
    r = sensor(8, noise=False).sample(client, looking_down(0.8))
    assert (r is not None) == echo
    if echo:
        assert r <= 0.8 + 1e-9  # the nearest part of the beam


def test_same_seed_same_stream_different_seed_different_stream(client, boxes):
    floor(boxes)

    def stream(seed):
        us = sensor(seed)
        return [us.sample(client, looking_down(h)) for h in np.linspace(0.1, 2.0, 60)]

    assert stream(9) == stream(9)
    assert stream(9) != stream(10)
