"""hil_arm.model: the arm's rigid-body model from its URDF, as the C++ SDK has it.

    from hil_arm.model import Model
    m = Model("configs/robots/dobdpf_5dof.urdf")
    tau_g = m.gravity(q)            # G(q) [N m]
    M = m.mass_matrix(q)            # [kg m^2]
    T = m.flange_pose(q)            # 4 x 4, translation [m]
    J = m.jacobian(q)               # 6 x dof: linear rows, then angular
"""
import hil_arm  # noqa: F401

from _hil_arm import Model  # noqa: F401
