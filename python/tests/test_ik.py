"""constraint.IkSolver on the PUMA 560: targets from numpy forward kinematics, batches."""
import json

import numpy as np
import pytest

import constraint
from conftest import angle_distance, forward_kinematics


@pytest.fixture(scope="module")
def puma(data_dir):
    path = data_dir / "mechanisms" / "puma560-ik.json"
    links = json.loads(path.read_text())["dh_chain"]["links"]
    return path, links, constraint.IkSolver(path)


def planted_targets(links, count, seed=17):
    rng = np.random.default_rng(seed)
    qs = rng.uniform(-np.pi, np.pi, size=(count, len(links)))
    return qs, np.array([forward_kinematics(links, q) for q in qs])


def test_planted_joint_values_are_among_the_solutions(puma):
    _, links, solver = puma
    assert solver.variable_names == [f"theta{i}" for i in range(1, 7)]
    assert isinstance(solver.plan, str) and solver.plan
    qs, targets = planted_targets(links, 4)
    for q, target in zip(qs, targets):
        result = solver.solve(target)
        assert result["reachable"] is True and result["unreachable"] is False
        assert result["complete"] is True
        assert result["solutions"]
        for s in result["solutions"]:
            assert s["joints"].shape == (6,)
            assert s["residual"] < 1e-9
            # Each solution reaches the target by the test's own DH products.
            assert np.max(np.abs(forward_kinematics(links, s["joints"]) - target)) < 1e-9
        assert any(s["certified"] for s in result["solutions"])
        assert min(angle_distance(s["joints"], q) for s in result["solutions"]) < 1e-7


def test_solve_batch_equals_solve_per_target(puma):
    _, links, solver = puma
    _, targets = planted_targets(links, 6, seed=3)
    assert targets.flags.c_contiguous and targets.dtype == np.float64
    one_by_one = [solver.solve(t) for t in targets]
    for threads in (1, 2):
        batch = solver.solve_batch(targets, threads=threads)
        assert len(batch) == len(targets)
        for got, want in zip(batch, one_by_one):
            assert len(got["solutions"]) == len(want["solutions"])
            for g, w in zip(got["solutions"], want["solutions"]):
                assert np.array_equal(g["joints"], w["joints"])
                assert g["certified"] == w["certified"]


def test_solve_batch_reads_any_layout(puma):
    _, links, solver = puma
    _, targets = planted_targets(links, 3, seed=5)
    want = solver.solve_batch(targets)
    # A read-only C-contiguous float64 array is read in place (nothing written to it).
    frozen = targets.copy()
    frozen.flags.writeable = False
    # Non-contiguous views and other dtypes are converted (forcecast) to the same result.
    spread = np.zeros((2 * len(targets), 4, 4))
    spread[::2] = targets
    strided = spread[::2]
    assert not strided.flags.c_contiguous
    fortran = np.asfortranarray(targets)
    assert not fortran.flags.c_contiguous
    as_lists = targets.tolist()
    for layout in (frozen, strided, fortran, as_lists):
        got = solver.solve_batch(layout)
        assert [len(r["solutions"]) for r in got] == [len(r["solutions"]) for r in want]
        for g, w in zip(got, want):
            for gs, ws in zip(g["solutions"], w["solutions"]):
                assert np.array_equal(gs["joints"], ws["joints"])
    assert np.array_equal(frozen, targets)
    assert solver.solve_batch(np.zeros((0, 4, 4))) == []


def test_dh_links_in_code_give_the_same_solutions(puma):
    _, links, solver = puma
    in_code = constraint.IkSolver([dict(joint="R", **{k: l[k] for k in ("d", "alpha", "a")}) for l in links],
                                  plan_samples=3, sigma=1e-4)
    assert in_code.variable_names == solver.variable_names
    _, targets = planted_targets(links, 1, seed=11)
    a, b = in_code.solve(targets[0]), solver.solve(targets[0])
    assert len(a["solutions"]) == len(b["solutions"])
    for s in a["solutions"]:
        assert min(angle_distance(s["joints"], t["joints"]) for t in b["solutions"]) < 1e-9


def test_bad_input_raises_value_error(puma, data_dir, tmp_path):
    _, _, solver = puma
    with pytest.raises(ValueError, match=r"\(N, 4, 4\)"):
        solver.solve_batch(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="threads"):
        solver.solve_batch(np.tile(np.eye(4), (2, 1, 1)), threads=0)
    with pytest.raises(ValueError, match="4x4"):
        solver.solve(np.eye(3))
    not_rigid = np.eye(4)
    not_rigid[0, 0] = 2.0
    with pytest.raises(ValueError, match=r"Ts\[1\]"):
        solver.solve_batch(np.stack([np.eye(4), not_rigid]))
    with pytest.raises(ValueError, match="no-such-arm.json"):
        constraint.IkSolver(tmp_path / "no-such-arm.json")
    with pytest.raises(ValueError, match="four-bar.json"):
        constraint.IkSolver(data_dir / "assemblies" / "four-bar.json")
    with pytest.raises(ValueError, match=r"links\[0\].joint"):
        constraint.IkSolver([{"joint": "X"}])
    with pytest.raises(ValueError, match=r"links\[0\]: unknown field 'alpah'"):
        constraint.IkSolver([{"joint": "R", "alpah": 1.0}])


def test_copy_solves_the_same(puma):
    import copy
    _, links, solver = puma
    twin = copy.deepcopy(solver)
    assert twin.plan == solver.plan
    _, targets = planted_targets(links, 1, seed=23)
    a, b = twin.solve(targets[0]), solver.solve(targets[0])
    assert [s["joints"].tolist() for s in a["solutions"]] == [s["joints"].tolist() for s in b["solutions"]]
