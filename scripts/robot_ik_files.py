#!/usr/bin/env python3
"""Writes data/mechanisms/{puma560,ur5,stanford-arm}-ik.json from data/robots/robots_dh.json.

Each file is the robot's DH chain with the target set to the forward kinematics of the
q_seed of its first ik_queries entry, computed here with plain 4x4 matrix products
(no numpy, no libconstraint). The tables are in standard DH,
A_i = Rz(theta_i + offset) Tz(d_i) Tx(a_i) Rx(alpha_i); Rx and Tx commute, so this is the
library's Rz Tz Rx Tx. Revolute joint limits are left out (full turn, every solution is
shown); a prismatic joint gets its stroke qlim mirrored to [-max|qlim|, max|qlim|] (plus its
offset), so both signs of its variable are searched.

Usage: python3 scripts/robot_ik_files.py   (from the repository root)
"""
import json
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = [("puma560", "puma560-ik"), ("ur5", "ur5-ik"), ("stanford_arm", "stanford-arm-ik")]
TITLES = {"puma560": "PUMA 560", "ur5": "UR5", "stanford_arm": "Stanford arm"}


def matmul(x, y):
    return [[sum(x[i][k] * y[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def dh(theta, d, a, alpha):
    """Standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    rz = [[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    tz = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]]
    tx = [[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    rx = [[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1]]
    return matmul(matmul(matmul(rz, tz), tx), rx)


def fk(links, q):
    t = [[float(i == j) for j in range(4)] for i in range(4)]
    for link, qi in zip(links, q):
        if link["type"] == "R":
            a_i = dh(qi + link["offset"], link["d"], link["a"], link["alpha"])
        else:
            a_i = dh(link["theta"], qi + link["offset"], link["a"], link["alpha"])
        t = matmul(t, a_i)
    t[3] = [0.0, 0.0, 0.0, 1.0]
    return t


def main():
    with open(os.path.join(ROOT, "data", "robots", "robots_dh.json")) as f:
        robots = json.load(f)["robots"]
    for key, name in ROBOTS:
        robot = robots[key]
        query = robot["ik_queries"][0]
        q = query["q_seed"]
        links = []
        variables = []
        for link in robot["links"]:
            if link["type"] == "R":
                links.append({"joint": "R", "d": link["d"], "alpha": link["alpha"], "a": link["a"]})
                variables.append(q[len(variables)] + link["offset"])
            else:
                # The stroke qlim mirrored to [-hi, hi]: the seed of robots_dh.json (d3 = 0.3 m)
                # lies below qlim[0] = 0.3048 m, and every solution of its pose has |d3| = 0.3,
                # so qlim itself would leave no solution (see the description).
                hi = max(abs(x) for x in link["qlim"])
                links.append({"joint": "P", "theta": link["theta"], "alpha": link["alpha"],
                              "a": link["a"], "range": [-hi + link["offset"], hi + link["offset"]]})
                variables.append(q[len(variables)] + link["offset"])
        description = (
            f"Inverse kinematics of the {TITLES[key]} (data/robots/robots_dh.json, standard DH, "
            f"which equals Rz Tz Rx Tx because Rx and Tx commute). The target is the forward "
            f"kinematics of q_seed {q} ({query['note']}), computed with plain 4x4 products by "
            f"scripts/robot_ik_files.py. Revolute joint limits are left out (full turn) so that "
            f"every solution is shown")
        if key == "stanford_arm":
            description += (
                "; the prismatic joint 3 has the range [-1.27, 1.27] m, its qlim [0.3048, 1.27] "
                "mirrored, so that both signs of d3 are searched and the 8 solutions are shown "
                "(half of them have d3 < 0, which the real arm cannot reach). With qlim itself "
                "there is no solution: this seed's d3 = 0.3 m (RTB-MATLAB's test pose) lies just "
                "below qlim's 0.3048 m, and all 8 solutions of the pose have |d3| = 0.3 m")
        description += "."
        doc = {
            "format": "constraint-mechanism/1",
            "name": name,
            "source": robot["source"],
            "description": description,
            "expected": {"seed": variables},
            "dh_chain": {"links": links, "target": fk(robot["links"], q)},
            "options": {"sigma": 0.0001},
        }
        path = os.path.join(ROOT, "data", "mechanisms", name + ".json")
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
        print(path)


if __name__ == "__main__":
    main()
