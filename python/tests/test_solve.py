"""constraint.solve on files: mechanism JSON and FreeCAD .asmt, and its errors."""
import json

import numpy as np
import pytest

import constraint


def test_6r_16_solutions_all_certified(data_dir):
    result = constraint.solve(data_dir / "mechanisms" / "6r-16-solutions.json")
    assert result["format"] == "constraint-result/1"
    assert result["complete"] is True
    assert result["variables"] == [f"theta{i}" for i in range(1, 7)]
    assert len(result["solutions"]) == 16
    for s in result["solutions"]:
        assert s["certified"] is True
        assert s["residual"] < 1e-9
        assert isinstance(s["values"], np.ndarray) and s["values"].shape == (6,)
        assert np.allclose(s["values"], [s["joints"][v] for v in result["variables"]], rtol=0, atol=0)
    # The sixteen solutions are distinct.
    values = np.array([s["values"] for s in result["solutions"]])
    gaps = [np.max(np.abs(values[i] - values[j])) for i in range(16) for j in range(i)]
    assert min(gaps) > 1e-3


def test_options_reach_the_search(data_dir):
    path = str(data_dir / "mechanisms" / "6r-16-solutions.json")
    result = constraint.solve(path, sigma=1e-3, threads=2, time_limit=60.0, max_boxes=0)
    assert result["settings"]["sigma"] == pytest.approx(1e-3)
    assert len(result["solutions"]) == 16
    stopped = constraint.solve(path, max_boxes=5)
    assert stopped["complete"] is False


def test_fourbar_asmt_nearest_mode_first(data_dir):
    # At the file's placement the assembly is solved part by part: the loop part lists
    # its two modes nearest first, and solutions[0] is each part at its nearest mode.
    result = constraint.solve(data_dir / "asmt" / "fourbar.asmt")
    loops = [p for p in result["parts"] if p["on_loops"]]
    assert len(loops) == 1
    modes = loops[0]["solutions"]
    assert len(modes) == 2
    assert all(m["certified"] for m in modes)
    assert modes[0]["placement_distance"] <= modes[1]["placement_distance"]
    first = result["solutions"][0]
    assert first["placement_distance"] == pytest.approx(modes[0]["placement_distance"])
    for name, value in modes[0]["joints"].items():
        assert first["joints"][name] == pytest.approx(value, abs=1e-12)
    bodies = [b["name"] for b in result["bodies"]]
    poses = first["pose_array"]
    assert poses.shape == (len(bodies), 4, 4)
    for b, name in enumerate(bodies):
        assert np.array_equal(poses[b], np.array(first["poses"][name]["matrix"]))
        rotation = poses[b][:3, :3]
        assert np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-9)
    assert first["joint_values"].shape == (len(result["joint_variables"]),)


def test_missing_file_raises_value_error_naming_it(tmp_path):
    missing = tmp_path / "no-such-arm.json"
    with pytest.raises(ValueError, match="no-such-arm.json"):
        constraint.solve(missing)


def test_invalid_file_raises_value_error_naming_it(tmp_path):
    bad = tmp_path / "broken-mechanism.json"
    bad.write_text(json.dumps({"format": "constraint-mechanism/1",
                               "dh_chain": {"links": [{"joint": "R", "alpha": "x"}]}}))
    with pytest.raises(ValueError, match="broken-mechanism.json") as raised:
        constraint.solve(bad)
    assert "\n" not in str(raised.value)
    not_json = tmp_path / "not-json.json"
    not_json.write_text("{")
    with pytest.raises(ValueError, match="not-json.json"):
        constraint.solve(not_json)
    unknown = tmp_path / "model.xyz"
    unknown.write_text("")
    with pytest.raises(ValueError, match="model.xyz"):
        constraint.solve(unknown)


def test_bad_options_raise(data_dir):
    path = data_dir / "mechanisms" / "6r-16-solutions.json"
    with pytest.raises(ValueError, match="sigma"):
        constraint.solve(path, sigma=-1.0)
    with pytest.raises(ValueError, match="threads"):
        constraint.solve(path, threads=0)
    with pytest.raises(ValueError, match="time_limit"):
        constraint.solve(path, time_limit=-2)
    with pytest.raises(TypeError, match="unknown option 'sgima'"):
        constraint.solve(path, sgima=1e-3)
    with pytest.raises(TypeError):
        constraint.solve(42)


def test_docstrings():
    for item in (constraint, constraint.solve, constraint.Assembly, constraint.Assembly.add_body,
                 constraint.Assembly.add_joint, constraint.Assembly.solve, constraint.IkSolver,
                 constraint.IkSolver.solve, constraint.IkSolver.solve_batch,
                 constraint.Assembly.__copy__, constraint.IkSolver.__deepcopy__):
        assert item.__doc__ and len(item.__doc__) > 15, item
