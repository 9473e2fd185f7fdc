"""Shared fixtures of the Python tests: the data folder and DH products in numpy."""
import os
import pathlib

import numpy as np
import pytest


@pytest.fixture(scope="session")
def data_dir():
    """The repository's data/ folder (CONSTRAINT_DATA_DIR when ctest runs the tests)."""
    return pathlib.Path(os.environ.get("CONSTRAINT_DATA_DIR",
                                       pathlib.Path(__file__).resolve().parents[2] / "data"))


def dh_matrix(theta, d, alpha, a):
    """Rz(theta) Tz(d) Rx(alpha) Tx(a), written out independently of the library."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def forward_kinematics(links, q):
    """The product of the links' DH matrices with revolute joint values q."""
    t = np.eye(4)
    for link, theta in zip(links, q):
        t = t @ dh_matrix(theta, link.get("d", 0.0), link.get("alpha", 0.0), link.get("a", 0.0))
    return t


def angle_distance(x, y):
    """Largest difference of two vectors of angles, modulo a full turn."""
    d = np.asarray(x) - np.asarray(y)
    return float(np.max(np.abs((d + np.pi) % (2 * np.pi) - np.pi)))
