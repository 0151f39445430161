#!/usr/bin/env python3
"""A joint PD with gravity compensation, holding the pose it starts in, on hil_arm.drive:
the same script drives hil-emulator or a real arm behind hil-bridge. The C++ example
(examples/cpp/joint_pd) in Python, the same arithmetic in the same order.

    joint_pd.py --drive EP --cycles N [--urdf FILE] [--kp NM_PER_RAD] [--kd NMS_PER_RAD]
"""
import argparse
import os
import sys
import time

from hil_arm import DATA_DIR
from hil_arm.drive import Error, Robot, Torques
from hil_arm.model import Model


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--drive", default="ipc:///tmp/hil-drive")
    p.add_argument("--cycles", type=int, default=1000)
    p.add_argument("--urdf", default=os.path.join(DATA_DIR, "configs/robots/dobdpf_5dof.urdf"))
    p.add_argument("--kp", type=float, default=200.0, help="[N m/rad] at every joint")
    p.add_argument("--kd", type=float, default=10.0, help="[N m s/rad] at every joint")
    a = p.parse_args()
    try:
        with Robot(a.drive, name="joint_pd.py") as robot:
            model = Model(a.urdf)
            if model.dof != robot.info.dof:
                sys.exit(f"joint_pd.py: {a.urdf} has {model.dof} joints, the drives {robot.info.dof}")
            goal = robot.read().q
            state = {"q_prev": goal.copy(), "qd": goal * 0.0}

            def pd(s, period_s):
                state["qd"] = 0.8 * state["qd"] + 0.2 * (s.q - state["q_prev"]) / period_s
                state["q_prev"] = s.q
                tau = a.kp * (goal - s.q) - a.kd * state["qd"] + model.gravity(s.q)
                return Torques(tau, finished=s.cycle + 1 >= a.cycles)

            start = time.monotonic()
            n = robot.control(pd)
            seconds = time.monotonic() - start
    except Error as e:
        sys.exit(f"joint_pd.py: {e}")
    print(f"cycles {n}, rate {n / seconds:.0f} cycles/s")


if __name__ == "__main__":
    main()
