"""constraint.Assembly: a four-bar built in code, checked against its closed form."""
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
