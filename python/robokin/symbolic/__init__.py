"""Exact symbolic kinematics and dynamics on sympy (optional dependency: ``pip install robokin[symbolic]``)."""

from robokin.symbolic.symbols import acceleration, joint, parameter, velocity

__all__ = ["acceleration", "joint", "parameter", "velocity"]
