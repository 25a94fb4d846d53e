#!/usr/bin/env python3
"""Reference dynamics of a serial chain of an MJCF model, computed by MuJoCo itself.

    python reference.py MODEL.xml --joints J1 J2 ... --tip NAME --states N --seed S [--gravity GX GY GZ]

Loads MODEL.xml with mujoco.MjModel.from_xml_path. The chain's joints are named, base to tip, in
eomgen's order; every other joint of the model stays at qpos = 0 and rests (eomgen locks it at
0). Constraints are disabled (joint limits and contacts would add forces eomgen does not model)
and `frictionloss` set to 0, so that mj_inverse gives M q̈ + C q̇ + g with the armature in M and
the damping in the passive force; the caller adds the Coulomb friction, for which the JSON gives
each chain joint's `frictionloss` as MuJoCo compiled it. For N random states it writes JSON to
stdout, each state with:

- q, qd, qdd: the chain's qpos, qvel, qacc;
- mass_matrix: mj_fullM's rows and columns of the chain's dofs (armature included);
- gravity: qfrc_bias at qvel = 0; coriolis: qfrc_bias at qd minus gravity (C q̇);
- tau: mj_inverse's qfrc_inverse (damping included, frictionloss left out);
- tip_pose: xpos and xmat of the tip body (or site_xpos, site_xmat of the tip site), world frame;
- jacobian: mj_jacBody (or mj_jacSite) of the tip, linear rows over angular rows, world axes;
- torque, qacc: a random generalised force on the chain (qfrc_applied) and the acceleration
  mj_forward gives under it at (q, qd), damping included, frictionloss left out. The model's other
  joints are free there, so the script refuses a model whose mass matrix couples them to the
  chain's: eomgen locks them, and the two accelerations would differ.
"""
import argparse
import json
import sys

import mujoco
import numpy as np


def fail(message):
    sys.exit(f"reference.py: error: {message}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model")
    parser.add_argument("--joints", nargs="+", required=True)
    parser.add_argument("--tip", required=True)
    parser.add_argument("--states", type=int, default=50)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--gravity", type=float, nargs=3)
    args = parser.parse_args()

    model = mujoco.MjModel.from_xml_path(args.model)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    if args.gravity is not None:
        model.opt.gravity[:] = args.gravity
    data = mujoco.MjData(model)

    joints = []
    for name in args.joints:
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if joint < 0:
            fail(f"no joint named {name!r}")
        if model.jnt_type[joint] not in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            fail(f"joint {name!r} is not a hinge or a slide")
        joints.append(joint)
    qpos_index = [model.jnt_qposadr[j] for j in joints]
    dof = [model.jnt_dofadr[j] for j in joints]
    frictionloss = model.dof_frictionloss[dof].tolist()
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, args.tip)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, args.tip)
    if body < 0 and site < 0:
        fail(f"no body or site named {args.tip!r}")

    model.dof_frictionloss[:] = 0.0
    rng = np.random.default_rng(args.seed)
    n = len(joints)
    states = []
    for _ in range(args.states):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)
        torque = rng.uniform(-5, 5, n)
        data.qpos[:] = 0.0
        data.qvel[:] = 0.0
        data.qacc[:] = 0.0
        data.qpos[qpos_index] = q

        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, full, data.qM)
        mass = full[np.ix_(dof, dof)]
        gravity = data.qfrc_bias[dof].copy()
        if body >= 0:
            rotation, translation = data.xmat[body].reshape(3, 3), data.xpos[body]
        else:
            rotation, translation = data.site_xmat[site].reshape(3, 3), data.site_xpos[site]
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        if body >= 0:
            mujoco.mj_jacBody(model, data, jacp, jacr, body)
        else:
            mujoco.mj_jacSite(model, data, jacp, jacr, site)
        jacobian = np.vstack([jacp[:, dof], jacr[:, dof]])
        others = [k for k in range(model.nv) if k not in dof]
        if np.any(full[np.ix_(dof, others)] != 0.0):
            fail("the chain's joints are coupled to the model's other joints in M: mj_forward would not lock them")

        data.qvel[dof] = qd
        mujoco.mj_forward(model, data)
        coriolis = data.qfrc_bias[dof] - gravity
        data.qacc[dof] = qdd
        mujoco.mj_inverse(model, data)
        tau = data.qfrc_inverse[dof].copy()

        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[dof] = torque
        mujoco.mj_forward(model, data)
        qacc = data.qacc[dof].copy()
        data.qfrc_applied[:] = 0.0

        states.append({
            "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(),
            "mass_matrix": mass.tolist(), "gravity": gravity.tolist(), "coriolis": coriolis.tolist(),
            "tau": tau.tolist(),
            "tip_pose": {"rotation": rotation.tolist(), "translation": translation.tolist()},
            "jacobian": jacobian.tolist(),
            "torque": torque.tolist(), "qacc": qacc.tolist(),
        })
    json.dump({"dof": n, "mujoco": mujoco.__version__, "gravity": model.opt.gravity.tolist(),
               "frictionloss": frictionloss, "states": states}, sys.stdout)


if __name__ == "__main__":
    main()
