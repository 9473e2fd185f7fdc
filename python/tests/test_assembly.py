"""constraint.Assembly built in code (a four-bar, gears, compound joints), checked against closed forms."""
import numpy as np
import pytest

import constraint

# Ground pivots A = (0, 0) and D = (3.5, 0); crank 1, coupler 3, rocker 2.5 (as
# data/assemblies/four-bar.json); the crank is driven at THETA.
CRANK, COUPLER, ROCKER, GROUND = 1.0, 3.0, 2.5, 3.5
THETA = 0.7


def at(x, y=0.0, z=0.0):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def four_bar():
    a = constraint.Assembly()
    for name in ("ground", "crank", "coupler", "rocker"):
        a.add_body(name, fixed=(name == "ground"))
    a.add_joint("A", "revolute", "ground", at(0), "crank", at(0), value=THETA)
    a.add_joint("B", "revolute", "crank", at(CRANK), "coupler", at(0))
    a.add_joint("C", "revolute", "coupler", at(COUPLER), "rocker", at(ROCKER))
    a.add_joint("D", "revolute", "ground", at(GROUND), "rocker", at(0), range=(-np.pi, np.pi))
    return a


def closed_form_c():
    """Both points C: the circle of radius COUPLER about B meets that of ROCKER about D."""
    b = np.array([CRANK * np.cos(THETA), CRANK * np.sin(THETA)])
    d = np.array([GROUND, 0.0])
    dist = np.linalg.norm(d - b)
    along = (COUPLER**2 - ROCKER**2 + dist**2) / (2 * dist)
    across = np.sqrt(COUPLER**2 - along**2)
    u = (d - b) / dist
    n = np.array([-u[1], u[0]])
    return b, d, [b + along * u + across * n, b + along * u - across * n]


def test_four_bar_poses_match_the_closed_form():
    a = four_bar()
    assert a.bodies == ["ground", "crank", "coupler", "rocker"]
    assert a.joints == ["A", "B", "C", "D"]
    result = a.solve()
    assert result["complete"] is True
    assert len(result["solutions"]) == 2
    bodies = [b["name"] for b in result["bodies"]]
    b, d, expected = closed_form_c()
    found = []
    for s in result["solutions"]:
        assert s["certified"] is True
        poses = dict(zip(bodies, s["pose_array"]))
        assert np.allclose(poses["ground"], np.eye(4), atol=1e-12)
        rz = np.eye(4)
        rz[:2, :2] = [[np.cos(THETA), -np.sin(THETA)], [np.sin(THETA), np.cos(THETA)]]
        assert np.allclose(poses["crank"], rz, atol=1e-9)
        # The coupler sits at B with its x axis towards C; the rocker at D towards C.
        coupler, rocker = poses["coupler"], poses["rocker"]
        assert np.allclose(coupler[:2, 3], b, atol=1e-9)
        assert np.allclose(rocker[:2, 3], d, atol=1e-9)
        c_from_coupler = (coupler @ np.array([COUPLER, 0, 0, 1]))[:2]
        c_from_rocker = (rocker @ np.array([ROCKER, 0, 0, 1]))[:2]
        assert np.allclose(c_from_coupler, c_from_rocker, atol=1e-9)
        for pose in (coupler, rocker):
            assert np.allclose(pose[2], [0, 0, 1, 0], atol=1e-9)  # planar: about z only
        found.append(c_from_coupler)
    # The two modes are the two intersections, one each.
    for c in expected:
        assert min(np.linalg.norm(f - c) for f in found) < 1e-9


def test_placement_lists_the_nearest_mode_first():
    a = four_bar()
    b, d, expected = closed_form_c()
    c = expected[1]
    def pose(origin, towards):
        angle = np.arctan2(towards[1] - origin[1], towards[0] - origin[0])
        t = at(*origin)
        t[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
        return t
    placement = {"ground": np.eye(4), "crank": pose((0, 0), b), "coupler": pose(b, c),
                 "rocker": pose(d, c)}
    result = a.solve(placement=placement)
    first = result["solutions"][0]
    assert first["placement_distance"] < 1e-6
    coupler = first["pose_array"][[x["name"] for x in result["bodies"]].index("coupler")]
    assert np.allclose((coupler @ np.array([COUPLER, 0, 0, 1]))[:2], c, atol=1e-9)
    # The same placement as a list, in body order.
    listed = a.solve(placement=[placement[n] for n in a.bodies])
    assert np.allclose(listed["solutions"][0]["pose_array"], first["pose_array"], atol=1e-12)


def test_invalid_assembly_raises_value_error():
    a = constraint.Assembly()
    a.add_body("ground", fixed=True)
    a.add_joint("pin", "revolute", "ground", np.eye(4), "crank", np.eye(4))
    with pytest.raises(ValueError, match="crank"):
        a.solve()
    with pytest.raises(ValueError, match="type"):
        a.add_joint("x", "hinge", "ground", np.eye(4), "ground", np.eye(4))
    with pytest.raises(ValueError, match="frame_a"):
        a.add_joint("x", "revolute", "ground", np.eye(3), "ground", np.eye(4))
    with pytest.raises(ValueError, match="range"):
        a.add_joint("x", "spherical", "ground", np.eye(4), "ground", np.eye(4), range=(0, 1))
    with pytest.raises(ValueError, match="placement"):
        four_bar().solve(placement=[np.eye(4)])


def test_copies_are_independent():
    import copy
    a = four_bar()
    b = copy.deepcopy(a)
    b.add_body("extra")
    assert a.bodies == ["ground", "crank", "coupler", "rocker"]
    assert copy.copy(a).joints == a.joints
    assert len(b.solve()["solutions"]) == 2


def rot_z(angle):
    t = np.eye(4)
    t[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    return t


def rot_x(angle):
    t = np.eye(4)
    t[1:3, 1:3] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    return t


def turn_of(pose):
    """The angle of a pose that turns about the world z."""
    return np.arctan2(pose[1, 0], pose[0, 0])


def wrapped(angle):
    return (angle + np.pi) % (2 * np.pi) - np.pi


# Two external gears on hinges to the ground: the pinion P at the origin, the wheel W at
# (3, 0); the mesh turns the wheel by -2 per turn of the pinion.
RATIO = -2.0


def gear_pair(pinion, offset=None):
    a = constraint.Assembly()
    for name in ("ground", "pinion", "wheel"):
        a.add_body(name, fixed=(name == "ground"))
    a.add_joint("P", "revolute", "ground", at(0), "pinion", at(0), value=pinion)
    a.add_joint("W", "revolute", "ground", at(3), "wheel", at(0))
    a.add_coupling("mesh", "gear", "P", "W", RATIO, offset=offset)
    return a


def test_meshing_gears_turn_by_the_ratio():
    offset = 0.3
    for pinion in (0.7, -1.2, 2.9):
        a = gear_pair(pinion, offset=offset)
        assert a.couplings == ["mesh"]
        result = a.solve()
        poses = dict(zip([b["name"] for b in result["bodies"]], result["solutions"][0]["pose_array"]))
        assert abs(wrapped(turn_of(poses["pinion"]) - pinion)) < 1e-9
        assert abs(wrapped(turn_of(poses["wheel"]) - (RATIO * pinion + offset))) < 1e-9
        assert np.allclose(poses["wheel"][:3, 3], [3, 0, 0], atol=1e-12)  # on its hinge


def test_a_coupling_without_offset_takes_the_placements():
    # The placement shows the wheel at 0.5 with the pinion at its driven 0.7: the offset
    # is 0.5 - RATIO * 0.7, so the wheel stays where it is shown.
    pinion, wheel = 0.7, 0.5
    a = gear_pair(pinion)
    result = a.solve(placement={"ground": np.eye(4), "pinion": rot_z(pinion), "wheel": at(3) @ rot_z(wheel)})
    poses = dict(zip([b["name"] for b in result["bodies"]], result["solutions"][0]["pose_array"]))
    offset = wheel - RATIO * pinion
    assert abs(wrapped(turn_of(poses["wheel"]) - (RATIO * pinion + offset))) < 1e-9


def test_invalid_couplings_raise_value_error_naming_the_field():
    a = gear_pair(0.7)
    with pytest.raises(ValueError, match="coupling 'x': kind"):
        a.add_coupling("x", "cam", "P", "W", 1.0)
    with pytest.raises(ValueError, match="coupling 'x': ratio"):
        a.add_coupling("x", "gear", "P", "W", float("nan"))
    b = gear_pair(0.7)
    b.add_coupling("y", "gear", "P", "nowhere", 1.0)
    with pytest.raises(ValueError, match="coupling 'y'.*joint_b"):
        b.solve()


def random_rigid(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    t = np.eye(4)
    t[:3, :3] = q
    t[:3, 3] = rng.uniform(-1, 1, size=3)
    return t


def test_an_angle_joint_holds_its_angle_between_the_z_axes():
    # An arm on the ground by an angle joint between random frames I (ground) and J
    # (arm), and a ball joint at a point of the arm: the solved poses keep
    # z_I . z_J = cos(angle). The placement is the arm turned off the constraint, so the
    # solve has to project it.
    rng = np.random.default_rng(7)
    angle = 1.1
    frame_i, frame_j = random_rigid(rng), random_rigid(rng)
    arm = frame_i @ rot_x(angle) @ np.linalg.inv(frame_j)  # z_I . z_J = cos(angle) here
    point = np.array([0.4, -0.2, 0.3, 1.0])  # the ball on the arm, in arm coordinates
    a = constraint.Assembly()
    a.add_body("ground", fixed=True)
    a.add_body("arm")
    a.add_compound_joint("tilt", "angle", "ground", frame_i, "arm", frame_j, angle=angle, range=(-5, 5))
    a.add_joint("ball", "spherical", "ground", at(*(arm @ point)[:3]), "arm", at(*point[:3]))
    assert a.joints == ["tilt", "ball"]
    shown = arm @ rot_z(0.05)
    result = a.solve(placement={"ground": np.eye(4), "arm": shown})
    names = [b["name"] for b in result["bodies"]]
    assert names[:2] == ["ground", "arm"] and all(n.startswith("tilt/") for n in names[2:])
    assert result["solutions"]
    for s in result["solutions"]:
        poses = dict(zip(names, s["pose_array"]))
        z_i = (poses["ground"] @ frame_i)[:3, 2]
        z_j = (poses["arm"] @ frame_j)[:3, 2]
        assert abs(z_i @ z_j - np.cos(angle)) < 1e-9
        ball = poses["arm"] @ point
        assert np.allclose(ball[:3], (arm @ point)[:3], atol=1e-9)


def test_a_constant_velocity_joint_adds_its_coupling():
    # Two shafts on hinges to the ground meeting at the origin at 30 degrees: driving the
    # input turns the output by the same angle about its own axis.
    bend, turn = np.pi / 6, 0.8
    tilt = np.eye(4)
    tilt[[0, 0, 2, 2], [0, 2, 0, 2]] = [np.cos(bend), np.sin(bend), -np.sin(bend), np.cos(bend)]
    flip = rot_x(np.pi)
    a = constraint.Assembly()
    for name in ("ground", "input", "output"):
        a.add_body(name, fixed=(name == "ground"))
    a.add_joint("in", "revolute", "ground", at(0, 0, -1), "input", np.eye(4), value=turn)
    a.add_joint("out", "revolute", "ground", tilt @ at(0, 0, 1), "output", np.eye(4))
    a.add_compound_joint("cv", "constant_velocity", "input", at(0, 0, 1), "output", at(0, 0, -1) @ flip)
    result = a.solve(placement={"ground": np.eye(4), "input": at(0, 0, -1), "output": tilt @ at(0, 0, 1)})
    names = [b["name"] for b in result["bodies"]]
    poses = dict(zip(names, result["solutions"][0]["pose_array"]))
    expected = tilt @ at(0, 0, 1) @ rot_z(turn)
    assert np.allclose(poses["output"], expected, atol=1e-9)


def test_invalid_compound_joints_raise_value_error_naming_the_field():
    a = constraint.Assembly()
    a.add_body("ground", fixed=True)
    a.add_body("arm")
    with pytest.raises(ValueError, match="compound joint 'x': type"):
        a.add_compound_joint("x", "hinge", "ground", np.eye(4), "arm", np.eye(4))
    with pytest.raises(ValueError, match="compound joint 'x': angle: missing"):
        a.add_compound_joint("x", "angle", "ground", np.eye(4), "arm", np.eye(4), range=(-1, 1))
    with pytest.raises(ValueError, match="compound joint 'x': angle: must be in"):
        a.add_compound_joint("x", "angle", "ground", np.eye(4), "arm", np.eye(4), angle=3.5, range=(-1, 1))
    with pytest.raises(ValueError, match="compound joint 'x': distance: a parallel joint takes no distance"):
        a.add_compound_joint("x", "parallel", "ground", np.eye(4), "arm", np.eye(4), distance=1.0)
    with pytest.raises(ValueError, match="compound joint 'x': range: missing"):
        a.add_compound_joint("x", "parallel", "ground", np.eye(4), "arm", np.eye(4))
    with pytest.raises(ValueError, match="compound joint 'x': distance"):
        a.add_compound_joint("x", "sph_sph", "ground", np.eye(4), "arm", np.eye(4), distance=-1.0)
    with pytest.raises(ValueError, match="compound joint 'x': frame_a"):
        a.add_compound_joint("x", "perpendicular", "ground", np.eye(3), "arm", np.eye(4), range=(-1, 1))
    assert a.joints == []
