"""Exact symbolic kinematics and dynamics on sympy (optional dependency: ``pip install robokin[symbolic]``)."""

from robokin.symbolic.lagrange import Body, Lagrangian, NumericDynamics, PlanarBody
from robokin.symbolic.symbols import acceleration, joint, parameter, velocity

__all__ = [
    "Body",
    "Lagrangian",
    "NumericDynamics",
    "PlanarBody",
    "acceleration",
    "joint",
    "parameter",
    "velocity",
]
