"""The infrared proximity sensor model: reading physics, calibration curves, bias, no echo."""

import numpy as np
import pybullet as p
import pytest

from sim.sensors.infrared import ADC_MAX, GAIN_COUNTS, MAX_RANGE, NEAR_FIELD, InfraredArray
from sim.sensors.materials import DEFAULT_MATERIAL, MATERIALS

MATERIAL_NAMES = list(MATERIALS)


class Scene:
    """A pybullet DIRECT world of primitive boxes, each with a surface material."""

    def __init__(self) -> None:
        self.client = p.connect(p.DIRECT)
        self.material: dict[int, str | None] = {}

    def box(self, top_z: float, material: str | None, x: float = 0.0, tilt_deg: float = 0.0) -> int:
        """A 200×200×40 mm block, tilted about X through the point (x, 0, top_z) on its top face."""
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.1, 0.1, 0.02], physicsClientId=self.client)
        a = np.radians(tilt_deg)
        centre = np.array([x, 0.0, top_z]) + 0.02 * np.array([0.0, np.sin(a), -np.cos(a)])
        orn = p.getQuaternionFromEuler([a, 0.0, 0.0])
        body = p.createMultiBody(
            0.0, shape, basePosition=centre, baseOrientation=orn, physicsClientId=self.client
        )
        self.material[body] = material
        return body

    def material_of(self, body: int, link: int) -> str | None:
        return self.material[body]

    def clear(self) -> None:
        for body in self.material:
            p.removeBody(body, physicsClientId=self.client)
        self.material.clear()


@pytest.fixture(scope="module")
def module_scene():
    scene = Scene()
    yield scene
    p.disconnect(scene.client)


@pytest.fixture
def scene(module_scene):
    yield module_scene
    module_scene.clear()


@pytest.fixture(scope="module")
def ir():
    return InfraredArray(np.random.default_rng(0))


def looking_down(x: float, height: float, y: float = 0.0) -> np.ndarray:
    """A sensor at (x, y, height) whose +Z points down the world's −Z."""
    pose = np.diag([1.0, -1.0, -1.0, 1.0])
    pose[:3, 3] = [x, y, height]
    return pose


def six(x: float, height: float) -> list[np.ndarray]:
    return [looking_down(x, height, y) for y in np.linspace(-0.025, 0.025, 6)]


@pytest.mark.parametrize("name", MATERIAL_NAMES)
def test_calibration_curve_is_monotonic_and_spans_the_range(ir, name):
    readings, distances = ir.calibration(name)
    assert np.all(np.diff(readings) > 0)
    assert np.all(np.diff(distances) < 0)
    assert distances[-1] == 0.0
    assert 0.035 <= distances[0] < MAX_RANGE
    assert readings[-1] <= ADC_MAX


def test_materials_differ(ir):
    at_15mm = {}
    for name in MATERIAL_NAMES:
        readings, distances = ir.calibration(name)
        at_15mm[name] = np.interp(0.015, distances[::-1], readings[::-1])
    values = np.sort(np.array(list(at_15mm.values())))
    assert np.all(values[1:] / values[:-1] > 1.2), at_15mm  # every pair at least 20 % apart
    assert at_15mm["white_ceramic"] > at_15mm["aluminium"] > at_15mm["wood"] > at_15mm["black_plastic"]


def test_materials_lists_aluminium_first(ir):
    assert ir.materials()[0] == "aluminium"
    assert set(ir.materials()) >= {"aluminium", "steel", "wood", "black_plastic", "white_ceramic"}


@pytest.mark.parametrize("name", ["aluminium", "wood", "white_ceramic"])
@pytest.mark.parametrize("d", [0.002, 0.010, 0.025, 0.035])
def test_calibrated_distance_at_normal_incidence(scene, name, d):
    ir = InfraredArray(np.random.default_rng(1))
    scene.box(0.0, name)
    poses = six(0.0, d)
    distances = np.array(
        [[ir.distance(r, name) for r in ir.sample(scene.client, poses, scene.material_of)] for _ in range(20)]
    )
    # far out on a dull surface the curve is flat and the noise worth more millimetres
    assert np.abs(distances - d).max() < (0.0015 if d < 0.03 else 0.003)
    assert abs(distances.mean() - d) < 0.0004


def test_readings_fall_with_distance_and_are_12_bit_counts(scene):
    ir = InfraredArray(np.random.default_rng(2))
    scene.box(0.0, "aluminium")
    heights = [0.001, 0.005, 0.010, 0.020, 0.030, 0.039]
    poses = [looking_down(0.0, h, y) for h, y in zip(heights, np.linspace(-0.05, 0.05, 6), strict=True)]
    r = ir.sample(scene.client, poses, scene.material_of)
    assert np.all(np.diff(r) < 0)
    assert np.array_equal(r, np.rint(r)) and r.min() > 0 and r.max() <= ADC_MAX


@pytest.mark.parametrize("height", [0.0405, 0.045, 0.100])
def test_no_echo_beyond_the_range(scene, height):
    ir = InfraredArray(np.random.default_rng(3))
    scene.box(0.0, "white_ceramic")  # the brightest surface
    for _ in range(20):
        assert np.all(ir.sample(scene.client, six(0.0, height), scene.material_of) == 0.0)
    assert ir.distance(0.0, "white_ceramic") is None


def test_no_echo_with_nothing_in_front(scene):
    ir = InfraredArray(np.random.default_rng(4))
    scene.box(0.0, "aluminium")
    looking_up = np.eye(4)
    looking_up[2, 3] = 0.001  # 1 mm above the block, facing away from it
    assert np.all(ir.sample(scene.client, [looking_up] * 6, scene.material_of) == 0.0)


def test_each_sensor_reads_its_own_surface_in_order(scene):
    ir = InfraredArray(np.random.default_rng(5))
    for i, name in enumerate(["black_plastic", "wood", "aluminium", "white_ceramic", "steel", "grey_paint"]):
        scene.box(0.0, name, x=0.3 * i)
    r = ir.sample(scene.client, [looking_down(0.3 * i, 0.015) for i in range(6)], scene.material_of)
    mean = ir.intensity(scene.client, [looking_down(0.3 * i, 0.015) for i in range(6)], scene.material_of)
    np.testing.assert_allclose(r, mean, rtol=0.05, atol=4)
    assert r[0] < r[5] < r[1] < r[4] < r[2] < r[3]


def test_an_unnamed_body_reflects_like_the_default_material(scene, ir):
    scene.box(0.0, None)
    poses = six(0.0, 0.012)
    unnamed = ir.intensity(scene.client, poses, scene.material_of)
    default = ir.intensity(scene.client, poses, lambda body, link: DEFAULT_MATERIAL)
    np.testing.assert_array_equal(unnamed, default)


def test_the_wrong_material_curve_biases_the_distance(scene, ir):
    d = 0.015
    scene.box(0.0, "white_ceramic", x=0.0)
    scene.box(0.0, "wood", x=0.3)
    poses = [looking_down(0.0, d), looking_down(0.3, d)]
    ceramic, wood = ir.intensity(scene.client, poses, scene.material_of)
    assert abs(ir.distance(ceramic, "white_ceramic") - d) < 1e-4
    assert abs(ir.distance(wood, "wood") - d) < 1e-4
    assert ir.distance(ceramic, "aluminium") < d - 0.001  # a brighter surface looks nearer
    assert ir.distance(wood, "aluminium") > d + 0.005  # a duller one farther


@pytest.mark.parametrize("name", ["aluminium", "steel", "wood"])
def test_oblique_incidence_biases_the_distance_away(scene, ir, name):
    d = 0.015
    biases = []
    for tilt in [0.0, 10.0, 20.0, 30.0]:
        scene.clear()
        scene.box(0.0, name, tilt_deg=tilt)  # the axis meets the surface at d whatever the tilt
        reading = ir.intensity(scene.client, [looking_down(0.0, d)], scene.material_of)[0]
        biases.append(ir.distance(reading, name) - d)
    assert abs(biases[0]) < 1e-4
    assert np.all(np.diff(biases) > 0)  # the more oblique, the farther it seems
    assert biases[2] > 0.0005


def test_specular_metal_is_more_sensitive_to_incidence_than_wood(scene, ir):
    d, tilt = 0.015, 20.0
    ratio = {}
    for name in ["steel", "wood"]:
        scene.clear()
        scene.box(0.0, name, tilt_deg=0.0)
        square = ir.intensity(scene.client, [looking_down(0.0, d)], scene.material_of)[0]
        scene.clear()
        scene.box(0.0, name, tilt_deg=tilt)
        ratio[name] = ir.intensity(scene.client, [looking_down(0.0, d)], scene.material_of)[0] / square
    assert ratio["steel"] < 0.6 < 0.85 < ratio["wood"] < 1.0


def test_the_beam_has_a_width_at_an_edge(scene, ir):
    scene.box(0.0, "aluminium")  # its edge is at x = 0.1
    d = 0.020  # the ring of rays meets the surface 2.8 mm around the axis
    poses = [looking_down(x, d) for x in [0.09, 0.099, 0.101, 0.11]]
    inside, axis_on, axis_off, outside = ir.intensity(scene.client, poses, scene.material_of)
    assert inside > axis_on > axis_off > outside == 0.0
    assert 0.5 * inside < axis_on < 0.95 * inside  # the ray beyond the edge is lost
    assert 0.05 * inside < axis_off < 0.5 * inside  # only the ray short of the edge returns


def test_same_seed_same_stream_different_seed_different_stream(scene):
    scene.box(0.0, "aluminium")
    poses = six(0.0, 0.02)

    def stream(seed):
        ir = InfraredArray(np.random.default_rng(seed))
        return np.array([ir.sample(scene.client, poses, scene.material_of) for _ in range(30)])

    assert np.array_equal(stream(7), stream(7))
    assert not np.array_equal(stream(7), stream(8))


def test_unknown_material_is_a_clear_error(ir):
    with pytest.raises(ValueError, match="unknown surface material 'gold'.*aluminium"):
        ir.calibration("gold")


@pytest.mark.parametrize("name", ["wood", "steel"])
def test_the_axis_ray_follows_the_reading_model(scene, name):
    ir = InfraredArray(np.random.default_rng(9), ring_rays=0)  # the axis alone: the bare formula
    scene.box(0.0, name)
    heights = np.array([0.0, 0.004, 0.012, 0.025, 0.038])
    got = ir.intensity(scene.client, [looking_down(0.0, h) for h in heights], scene.material_of)
    rho = MATERIALS[name].reflectance(1.0)
    np.testing.assert_allclose(got, GAIN_COUNTS * rho * (NEAR_FIELD / (heights + NEAR_FIELD)) ** 2, rtol=1e-6)
    readings, distances = ir.calibration(name)
    assert np.all(np.diff(readings) > 0) and distances[-1] == 0.0
