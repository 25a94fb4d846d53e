#!/usr/bin/env python3
"""Reference dynamics of a URDF serial chain, computed by Pinocchio's own URDF reader.

    python reference.py URDF --base BASE_LINK --tip TIP_LINK --states N --seed S [--gravity GX GY GZ]

Loads URDF with pinocchio.buildModelFromUrdf (fixed base, no root joint; <mimic> tags ignored, so a
mimic joint is an independent joint), keeps the moving joints on the path BASE -> TIP and locks
every other moving joint at 0 (pinocchio.buildReducedModel), then writes JSON to stdout with, for N
random states, rnea / crba / aba results and the tip's pose and Jacobian in the BASE link's frame.
See README.md next to this file for the fields and conventions.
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


def random_state(model, rng):
    """(q for Pinocchio, one angle/position per dof, qd, qdd, tau_in)."""
    q, angles = pin.neutral(model), []
    for joint in model.joints[1:]:
        i = joint.idx_q
        if joint.nq == 2 and joint.nv == 1:  # continuous: q = (cos t, sin t), no limits
            t = rng.uniform(-np.pi, np.pi)
            q[i:i + 2] = np.cos(t), np.sin(t)
        elif joint.nq == 1:  # revolute / prismatic: inside finite, non-empty limits, else [-pi, pi]
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            t = rng.uniform(lo, hi) if np.isfinite(lo) and np.isfinite(hi) and hi > lo else rng.uniform(-np.pi, np.pi)
            q[i] = t
        else:
            fail(f"unsupported joint {joint.shortname()} on the chain (nq={joint.nq}, nv={joint.nv})")
        angles.append(t)
    qd, qdd, tau_in = (rng.uniform(-2.0, 2.0, model.nv) for _ in range(3))
    return q, angles, qd, qdd, tau_in


def evaluate(model, data, base, tip, q, qd, qdd, tau_in):
    """All outputs of one state (see README.md). Pinocchio's results live in `data`: copy them."""
    zero = np.zeros(model.nv)
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    gravity = pin.rnea(model, data, q, zero, zero).copy()
    coriolis = pin.rnea(model, data, q, qd, zero) - gravity
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T  # crba fills the upper triangle
    forward = pin.aba(model, data, q, qd, tau_in).copy()
    # Self-checks: rnea(q,0,qdd) - g = M qdd, and aba inverts rnea.
    scale = 1.0 + np.abs(tau).max()
    assert np.abs(pin.rnea(model, data, q, zero, qdd) - gravity - mass @ qdd).max() < 1e-10 * scale
    assert np.abs(pin.aba(model, data, q, qd, tau) - qdd).max() < 1e-8 * scale

    pin.framesForwardKinematics(model, data, q)
    r_base = data.oMf[base].rotation.copy()
    pose = data.oMf[base].actInv(data.oMf[tip])  # oMbase^-1 * oMtip
    jac = pin.computeFrameJacobian(model, data, q, tip, pin.LOCAL_WORLD_ALIGNED)  # world axes
    jac = np.vstack([r_base.T @ jac[:3], r_base.T @ jac[3:]])  # base axes, rows vx vy vz wx wy wz
    return {
        "tau": tau.tolist(), "mass_matrix": mass.tolist(), "gravity": gravity.tolist(),
        "coriolis": coriolis.tolist(), "tau_in": tau_in.tolist(), "forward_dynamics": forward.tolist(),
        "tip_pose": {"rotation": pose.rotation.tolist(), "translation": pose.translation.tolist()},
        "jacobian": jac.tolist(),
    }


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
    for _ in range(args.states):
        q, angles, qd, qdd, tau_in = random_state(model, rng)
        state = {"q": angles, "qd": qd.tolist(), "qdd": qdd.tolist()}
        state.update(evaluate(model, data, base, tip, q, qd, qdd, tau_in))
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
