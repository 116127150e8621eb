"""``robokin dynamics``: τ of a motion, D, C and g on request, text and JSON, and errors."""

import json
from math import pi

import numpy as np
import pytest

import robokin as rk
from robokin.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


Q = ["0", "-pi/2", "0.3", "-pi/2", "0", "0"]
QD = ["0.1", "-0.2", "0", "0.4", "0", "-1"]
QDD = ["1", "0", "-0.5", "0", "0", "0"]


def test_json_holds_tau_and_the_matrices(capsys):
    code, out, _ = run(
        capsys, "dynamics", "puma560", "--q", *Q, "--qd", *QD, "--qdd", *QDD, "--all", "--json"
    )
    assert code == 0
    data = json.loads(out)
    robot = rk.models.load("puma560")
    q = np.array([0, -pi / 2, 0.3, -pi / 2, 0, 0])
    qd, qdd = np.array(data["qd"], dtype=float), np.array(data["qdd"], dtype=float)
    np.testing.assert_array_equal(qd, [0.1, -0.2, 0, 0.4, 0, -1])
    np.testing.assert_array_equal(data["tau"], robot.inverse_dynamics(q, qd, qdd))
    np.testing.assert_array_equal(data["mass_matrix"], robot.mass_matrix(q))
    np.testing.assert_array_equal(data["coriolis"], robot.coriolis_matrix(q, qd))
    np.testing.assert_array_equal(data["gravity_torque"], robot.gravity_torque(q))


def test_text_defaults_and_flags(capsys):
    code, out, _ = run(capsys, "dynamics", "puma560", "--mass-matrix")
    assert code == 0
    robot = rk.models.load("puma560")
    assert "qd = [0, 0, 0, 0, 0, 0], qdd = [0, 0, 0, 0, 0, 0]" in out
    assert "D (mass matrix) =" in out and "Coriolis" not in out
    # At rest, τ is the gravity torque at the home pose.
    g = robot.gravity_torque(robot.home)
    assert f"{g[1]:.6g}" in out.split("D (mass")[0] and abs(g[1]) > 1


def test_gravity_option(capsys):
    code, out, _ = run(
        capsys, "dynamics", "puma560", "--gravity", "0", "0", "0", "--gravity-torque", "--json"
    )
    assert code == 0
    assert json.loads(out)["gravity_torque"] == [0.0] * 6


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["dynamics", "stanford_rrpr"], "link 1 ('q1') has no mass"),
        (["dynamics", "puma560", "--qd", "1", "2"], "--qd needs 6 values"),
        (["dynamics", "puma560", "--qdd", "x"], "--qdd:"),
        (["dynamics", "puma560", "--gravity", "0", "-9.81"], "--gravity needs 3 values"),
    ],
)
def test_errors(capsys, argv, fragment):
    code, _, err = run(capsys, *argv)
    assert code == 2 and fragment in err
