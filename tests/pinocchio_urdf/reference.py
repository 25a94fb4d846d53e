#!/usr/bin/env python3
"""Reference dynamics of a URDF serial chain, computed by Pinocchio's own URDF reader.

    python reference.py URDF --base BASE_LINK --tip TIP_LINK --states N --seed S [--gravity GX GY GZ]

Loads URDF with pinocchio.buildModelFromUrdf (fixed base, no root joint; <mimic> tags ignored, so a
mimic joint is an independent joint), keeps the moving joints on the path BASE -> TIP and locks
every other moving joint at 0 (pinocchio.buildReducedModel), then writes JSON to stdout with, for N
random states, rnea / crba / aba results, their derivatives, the kinetic energy, and the tip's
pose, Jacobian and bias acceleration in the BASE link's frame. The first state's derivatives and
bias acceleration are checked against central differences. See README.md next to this file for
the fields and conventions.
"""
import argparse
import json
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin


def fail(message):
    sys.exit(f"reference.py: error: {message}")


def link_frame(model, name):
    """Id of the BODY frame Pinocchio made for the URDF link `name`."""
    if not model.existFrame(name, pin.FrameType.BODY):
        links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        fail(f"no link named {name!r}; links: {', '.join(links)}")
    return model.getFrameId(name, pin.FrameType.BODY)


def chain_joint_names(model, base, tip):
    """Names of the moving joints from link `base` to link `tip`, base to tip.

    Pinocchio keeps the URDF tree in the frames: every link and every joint (moving or fixed)
    has a frame, whose parentFrame is the frame before it in the URDF. Walk up from the tip.
    """
    base_frame, frame, path = link_frame(model, base), link_frame(model, tip), []
    while frame != base_frame:
        if frame == 0:
            fail(f"link {base!r} is not an ancestor of link {tip!r}")
        path.append(model.frames[frame])
        frame = path[-1].parentFrame
    joints = [f.name for f in reversed(path) if f.type == pin.FrameType.JOINT]
    if not joints:
        fail(f"no moving joint between links {base!r} and {tip!r}")
    return joints


def reduced_model(model, chain):
    """`model` with every moving joint not in `chain` locked at 0 (neutral)."""
    q0 = pin.neutral(model)  # revolute/prismatic: 0; continuous (nq=2): (cos 0, sin 0)
    locked = [j for j in range(1, model.njoints) if model.names[j] not in chain]
    reduced = pin.buildReducedModel(model, locked, q0) if locked else model.copy()
    joints = list(reduced.names)[1:]
    assert joints == chain, f"reduced model's joints {joints} != chain {chain}"
    reduced.armature = np.zeros(reduced.nv)  # no rotor inertia (damping/friction are unused anyway)
    return reduced, [model.names[j] for j in locked]


def configuration(model, angles):
    """Pinocchio's q for one angle/position per dof: continuous joints (nq=2) get (cos t, sin t)."""
    q = pin.neutral(model)
    for joint, t in zip(model.joints[1:], angles):
        i = joint.idx_q
        if joint.nq == 2 and joint.nv == 1:
            q[i:i + 2] = np.cos(t), np.sin(t)
        else:
            q[i] = t
    return q


def random_state(model, rng):
    """(q for Pinocchio, one angle/position per dof, qd, qdd, tau_in)."""
    angles = []
    for joint in model.joints[1:]:
        i = joint.idx_q
        if joint.nq == 2 and joint.nv == 1:  # continuous: no limits
            t = rng.uniform(-np.pi, np.pi)
        elif joint.nq == 1:  # revolute / prismatic: inside finite, non-empty limits, else [-pi, pi]
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            t = rng.uniform(lo, hi) if np.isfinite(lo) and np.isfinite(hi) and hi > lo else rng.uniform(-np.pi, np.pi)
        else:
            fail(f"unsupported joint {joint.shortname()} on the chain (nq={joint.nq}, nv={joint.nv})")
        angles.append(t)
    qd, qdd, tau_in = (rng.uniform(-2.0, 2.0, model.nv) for _ in range(3))
    return configuration(model, angles), angles, qd, qdd, tau_in


def symmetric_from_upper(matrix):
    """`matrix`'s upper triangle mirrored into its lower one (crba and aba's Minv fill only the upper)."""
    return np.triu(matrix) + np.triu(matrix, 1).T


def tip_jacobian(model, data, base, tip, q):
    """The tip frame's geometric Jacobian at q, rows vx vy vz wx wy wz, in the BASE link's axes."""
    pin.framesForwardKinematics(model, data, q)
    r_base = data.oMf[base].rotation
    jac = pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)  # world axes
    return np.vstack([r_base.T @ jac[:3], r_base.T @ jac[3:]])


def evaluate(model, data, base, tip, q, qd, qdd, tau_in):
    """All outputs of one state (see README.md). Pinocchio's results live in `data`: copy them."""
    zero = np.zeros(model.nv)
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    # The wrench each joint transmits, [f, n] about the origin of its frame (the URDF child
    # link's) in its axes, from the body before it on the body after it.
    wrenches = [np.concatenate([f.linear, f.angular]).tolist() for f in data.f[1:]]
    gravity = pin.rnea(model, data, q, zero, zero).copy()
    coriolis = pin.rnea(model, data, q, qd, zero) - gravity
    mass = symmetric_from_upper(pin.crba(model, data, q))
    forward = pin.aba(model, data, q, qd, tau_in).copy()
    kinetic = float(pin.computeKineticEnergy(model, data, q, qd))

    # Derivatives with respect to v: for a continuous joint (nq=2, nv=1), its angle.
    pin.computeRNEADerivatives(model, data, q, qd, qdd)  # gravity included
    dtau_dq, dtau_dqd = data.dtau_dq.copy(), data.dtau_dv.copy()
    pin.computeABADerivatives(model, data, q, qd, tau_in)
    dqdd_dq, dqdd_dqd = data.ddq_dq.copy(), data.ddq_dv.copy()
    minv = symmetric_from_upper(data.Minv)

    # Self-checks: rnea(q,0,qdd) - g = M qdd, aba inverts rnea, T = qd.M.qd/2, Minv M = I.
    scale = 1.0 + np.abs(tau).max()
    assert np.abs(pin.rnea(model, data, q, zero, qdd) - gravity - mass @ qdd).max() < 1e-10 * scale
    assert np.abs(pin.aba(model, data, q, qd, tau) - qdd).max() < 1e-8 * scale
    assert abs(kinetic - 0.5 * qd @ mass @ qd) < 1e-10 * (1.0 + abs(kinetic))
    assert np.abs(minv @ mass - np.eye(model.nv)).max() < 1e-8

    pin.framesForwardKinematics(model, data, q)
    r_base = data.oMf[base].rotation.copy()
    pose = data.oMf[base].actInv(data.oMf[tip])  # oMbase^-1 * oMtip
    jac = tip_jacobian(model, data, base, tip, q)

    # The tip's acceleration at qdd = 0 (Jdot qd): classical linear acceleration of its origin
    # (spatial acceleration + w x v) and angular acceleration, in world axes, then base axes.
    pin.forwardKinematics(model, data, q, qd, zero)
    pin.updateFramePlacements(model, data)
    acc = pin.getFrameClassicalAcceleration(model, data, tip, pin.LOCAL_WORLD_ALIGNED)
    bias = np.concatenate([r_base.T @ acc.linear, r_base.T @ acc.angular])
    return {
        "tau": tau.tolist(), "mass_matrix": mass.tolist(), "gravity": gravity.tolist(),
        "coriolis": coriolis.tolist(), "tau_in": tau_in.tolist(), "forward_dynamics": forward.tolist(),
        "tip_pose": {"rotation": pose.rotation.tolist(), "translation": pose.translation.tolist()},
        "jacobian": jac.tolist(), "kinetic_energy": kinetic, "tip_bias_acceleration": bias.tolist(),
        "dtau_dq": dtau_dq.tolist(), "dtau_dqd": dtau_dqd.tolist(),
        "dqdd_dq": dqdd_dq.tolist(), "dqdd_dqd": dqdd_dqd.tolist(), "minv": minv.tolist(),
        "joint_wrenches": wrenches,
    }


def check_by_differences(model, data, base, tip, angles, qd, qdd, tau_in, state, h=1e-5):
    """Asserts one state's derivatives and bias acceleration against central differences.

    Perturbs the angles/positions themselves and rebuilds q with `configuration` (cos/sin for a
    continuous joint), independently of Pinocchio's integrate:
    - dtau_dq, dtau_dqd: of rnea(q, qd, qdd) in each angle and each velocity;
    - dqdd_dq, dqdd_dqd: of aba(q, qd, tau_in) likewise;
    - tip_bias_acceleration = d/dt J(q + t qd) qd at t = 0 (qd constant).
    Each to 1e-6 relative to the largest entry of the matrix or vector checked (or 1).
    """
    angles = np.array(angles)

    def central(function, x, direction):
        return (function(x + h * direction) - function(x - h * direction)) / (2.0 * h)

    def columns(function, x):
        return np.column_stack([central(function, x, e) for e in np.eye(model.nv)])

    def rnea(a, v):
        return pin.rnea(model, data, configuration(model, a), v, qdd).copy()

    def aba(a, v):
        return pin.aba(model, data, configuration(model, a), v, tau_in).copy()

    def jacobian(a):
        return tip_jacobian(model, data, base, tip, configuration(model, a))

    checks = {
        "dtau_dq": columns(lambda a: rnea(a, qd), angles),
        "dtau_dqd": columns(lambda v: rnea(angles, v), qd),
        "dqdd_dq": columns(lambda a: aba(a, qd), angles),
        "dqdd_dqd": columns(lambda v: aba(angles, v), qd),
        "tip_bias_acceleration": central(jacobian, angles, qd) @ qd,
    }
    for key, numeric in checks.items():
        value = np.array(state[key])
        error = np.abs(value - numeric).max()
        assert error <= 1e-6 * max(1.0, np.abs(value).max()), f"{key}: {error:.3g} from central differences"


def right_angles_exact(urdf, tolerance):
    """The URDF's text with every `rpy` angle and revolute limit within `tolerance` (rad) of a
    multiple of pi/2 written as that multiple in full precision (files round pi/2 to
    1.57079632679): the file as its author meant it, for a comparison not limited by its rounding."""
    tree = ET.parse(urdf)

    def exact(text):
        values = []
        for word in text.split():
            value = float(word)
            multiple = round(value / (np.pi / 2)) * (np.pi / 2)
            values.append(repr(multiple + 0.0) if abs(value - multiple) <= tolerance else word)
        return " ".join(values)

    for origin in tree.getroot().iter("origin"):
        if origin.get("rpy") is not None:
            origin.set("rpy", exact(origin.get("rpy")))
    for joint in tree.getroot().iter("joint"):
        limit = joint.find("limit")
        if joint.get("type") == "revolute" and limit is not None:
            for end in ("lower", "upper"):
                if limit.get(end) is not None:
                    limit.set(end, exact(limit.get(end)))
    return ET.tostring(tree.getroot(), encoding="unicode")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("urdf")
    parser.add_argument("--base", required=True, help="name of the chain's base link")
    parser.add_argument("--tip", required=True, help="name of the chain's tip link")
    parser.add_argument("--states", type=int, default=5, help="number of random states")
    parser.add_argument("--seed", type=int, default=0, help="seed of numpy.random.default_rng")
    parser.add_argument("--gravity", type=float, nargs=3, metavar=("GX", "GY", "GZ"),
                        help="gravity in the BASE link's frame (default: Pinocchio's (0,0,-9.81) in the root link's frame)")
    parser.add_argument("--right-angles", type=float, metavar="TOL",
                        help="read angles within TOL rad of a multiple of pi/2 as that multiple (default: as written)")
    args = parser.parse_args()

    if args.right_angles is None:
        full = pin.buildModelFromUrdf(args.urdf)  # fixed base; default mimic=False
    else:
        full = pin.buildModelFromXML(right_angles_exact(args.urdf, args.right_angles))
    chain = chain_joint_names(full, args.base, args.tip)
    model, locked = reduced_model(full, chain)
    base, tip = link_frame(model, args.base), link_frame(model, args.tip)
    mimic = {j.get("name") for j in ET.parse(args.urdf).getroot().iter("joint") if j.find("mimic") is not None}

    # Every remaining joint is downstream of BASE, so BASE's placement does not depend on q.
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    r_base = data.oMf[base].rotation.copy()
    g_world = r_base @ np.array(args.gravity) if args.gravity else model.gravity.linear.copy()
    model.gravity = pin.Motion(g_world, np.zeros(3))

    rng = np.random.default_rng(args.seed)
    states = []
    for k in range(args.states):
        q, angles, qd, qdd, tau_in = random_state(model, rng)
        state = {"q": angles, "qd": qd.tolist(), "qdd": qdd.tolist()}
        state.update(evaluate(model, data, base, tip, q, qd, qdd, tau_in))
        if k == 0:  # once per run
            check_by_differences(model, data, base, tip, angles, qd, qdd, tau_in, state)
        states.append(state)

    json.dump({
        "urdf": args.urdf, "base": args.base, "tip": args.tip, "pinocchio": pin.__version__,
        "seed": args.seed, "dof": model.nv, "joints": chain, "locked": locked,
        "mimic": [j for j in chain if j in mimic],  # chain joints with a <mimic> tag, taken as independent
        "joint_models": [j.shortname() for j in model.joints[1:]],
        "gravity_in_base": (r_base.T @ g_world).tolist(), "states": states,
    }, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
