#!/usr/bin/env python3
"""An independent model of eomgen's robot descriptions in CasADi, for cross-checking.

It shares nothing with eomgen but the description file: it reads the TOML itself, builds the
chain's frames from its rows (DH parameters, or a URDF-style origin and axis) as CasADi SX
expressions, forms the Lagrangian from each body's centre-of-mass position and rotation (angular
velocities come from automatic differentiation of the rotation matrices, not from joint axes)
and differentiates it.

Input (stdin, JSON):
    {"cases": [{"description": "robots/arm.toml",
                "states": [{"q": [...], "qd": [...], "qdd": [...], "tool_wrench": [...]},
                           ...]}, ...]}
Output (stdout, JSON), one list per case, one entry per state:
    {"results": [[{"tool_pose": [x, y, phi], "jacobian": [[...], [...], [...]],
                   "mass_matrix": [[...], ...], "coriolis": [...], "gravity": [...],
                   "tau": [...], "tool_transform": [[...], ...], "jacobian6": [[...], ...],
                   "jacobian_dot_qd": [...], "jacobian6_dot_qd": [...],
                   "joint_wrenches": [[fx, fy, fz, mx, my, mz], ...],
                   "tau_loaded": [...], "joint_wrenches_loaded": [[...], ...],
                   "inverse_dynamics_derivatives": [[...], ...],
                   "forward_dynamics_derivatives": [[...], ...], "regressor": [[...], ...]},
                  ...], ...]}
where "coriolis" is C(q, qd) qd and "tau" = M qdd + C qd + g + friction. Any serial chain:
planar or spatial, any gravity 3-vector, full inertia tensors, either DH convention, rows placed
by DH parameters or by a URDF-style origin and axis (see `Origin`), mixed as the file has them,
revolute, prismatic, helical and fixed rows (bodies on any of them, given by mass, com and inertia or by a
shape and its density or mass, whose inertia the script computes itself). "tool_transform" is
0T_tool (4x4 homogeneous, row-major, translation in m) and "jacobian6" the 6xN geometric
Jacobian of the tool frame's origin in the base frame, rows vx, vy, vz (∂p/∂q of the tool
origin), wx, wy, wz (∂ω/∂q̇, ω from Ṙ Rᵀ of the tool rotation). "tool_pose" (x, y and the angle of the tool's x axis about
z) and the 3-row "jacobian" (vx, vy, wz) are the planar API's and mean something only for a
chain in the x-y plane; they are computed for every chain. "joint_wrenches" comes from a
recursive Newton–Euler force pass (below), not from the Lagrangian: each joint's reaction force
and moment at the origin of the joint's frame (the frame of the body after the joint, at the
joint: a modified DH row's and an origin row's own frame; a standard DH row's frame before the
factors after the joint's, z along the joint's axis), in its axes, friction and armature not
included.
"jacobian_dot_qd" and "jacobian6_dot_qd" are J̇ q̇ of the two Jacobians, ∂(J q̇)/∂q q̇.
"tool_wrench" (six numbers, optional: zero) is a load [fx, fy, fz, mx, my, mz] on the robot at
its tool, in base axes about the tool frame's origin: "tau_loaded" is tau − jacobian6ᵀ
tool_wrench (the Lagrangian's torques and the differentiated Jacobian), and
"joint_wrenches_loaded" the force pass with the load on the last body.
"inverse_dynamics_derivatives" is ∂τ/∂q stacked on ∂τ/∂q̇ (2N x N), and
"forward_dynamics_derivatives" ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ stacked (3N x N) of q̈ = M⁻¹ (τ − C q̇ − g −
friction) with the state's "qdd" read as τ: all by CasADi's automatic differentiation.
"regressor" is ∂τ/∂π (N x 13N) of a Lagrangian whose bodies are symbolic standard parameters,
thirteen per joint in the joint's frame (see `regressor`).

With `--export-c DIR`, also writes CasADi-generated C of each case's inverse dynamics to DIR.

With `--export-bench DIR DESCRIPTION...` (no stdin, no stdout JSON), writes for each description
the C of the benchmarks in `bench/`, one file `DIR/<name>_<function>_<form>.c` (and header) per
function of the same name, with dense outputs (matrices column-major):
    form "ad" (the Lagrangian differentiated, as above): tool_pose, jacobian, mass_matrix,
        gravity, inverse_dynamics (its C q̇ and forward dynamics are as large as its inverse
        dynamics and slower than the "ne" form's, so they are left out);
    form "ne" (a recursive Newton–Euler in SX, spatial vectors in each row's frame, friction and
        armature included): inverse_dynamics, coriolis, gravity, mass_matrix as the derivative
        of its torques with respect to qdd, and forward_dynamics as M \\ (tau - bias) by
        CasADi's symbolic solve of those two;
    and, in form "ne", for the descriptions whose `name` is in the comma-separated list of
        `--derivatives NAMES`: inverse_dynamics_derivatives = jacobian(tau, [q; qd]) (N x 2N:
        dtau/dq, then dtau/dqd) and forward_dynamics_derivatives = jacobian(M \\ (tau - bias),
        [q; qd; tau]) (N x 3N: dqdd/dq, dqdd/dqd, M^-1), CasADi's automatic differentiation of
        the expressions above (the Panda's are 250 kB and 1.2 MB of C, so only a few cases).
Every exported Function is built with CasADi's common-subexpression elimination (`cse`).
Both forms hold for spatial chains too (checked against Corke's Robotics Toolbox for Python on
the PUMA 560 and the Panda), but the "ad" C grows fast with N: the Panda's "ad"
inverse_dynamics is about 1 MB of C and takes minutes at -O3, its "ne" one 33 kB and about 1 s.
"""

import argparse
import json
import math
import re
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca


# --------------------------------------------------------------------------------------------
# Reading a description


@dataclass
class Body:
    """Mass properties in the frame of the row that carries the body."""

    mass: float
    com: list  # [x, y, z]
    inertia: list  # 3x3 about the centre of mass


@dataclass
class DH:
    """A row placed by DH parameters in the file's convention, angles in radians: standard
    T = Rz(θ) Tz(d) Tx(a) Rx(α), modified T = Rx(α) Tx(a) Rz(θ) Tz(d), the joint variable adding
    to θ (revolute) or d (prismatic), or to θ and, times the pitch, to d (helical, a screw about
    z). The joint's frame, where the body after it is described and its wrench reported, is the
    row's own frame in the modified convention (Craig's frame i, on the joint), and in the
    standard one the row's frame before the factors after the one the variable adds to (θ's for
    a helical joint); the joint's axis is that frame's z."""

    convention: str  # "standard" | "modified"
    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0

    @property
    def joint_axis(self):
        """The joint's unit axis in the joint's frame: z."""
        return ca.DM([0.0, 0.0, 1.0])

    def transform(self, kind, q, pitch=0.0):
        """The transform from the frame before the row to the frame after it, q its joint
        variable (unused by a fixed row), `pitch` a helical joint's, m/rad."""
        theta, d = self.theta, self.d
        if kind in ("revolute", "helical"):
            theta = theta + q
        if kind == "helical":
            d = d + pitch * q
        elif kind == "prismatic":
            d = d + q
        return row_transform(self.convention, self.a, self.alpha, d, theta)

    def after_joint(self, kind):
        """The row's frame in the joint's frame, a 4x4: in the standard convention the factors
        of Rz(θ) Tz(d) Tx(a) Rx(α) after the one the joint variable adds to (after Rz for a
        revolute or helical row, after Tz for a prismatic one); in the modified one the
        identity."""
        if self.convention == "modified":
            return ca.DM.eye(4)
        tail = trans(self.a, 0.0, 0.0) @ rot_x(self.alpha)
        return trans(0.0, 0.0, self.d) @ tail if kind in ("revolute", "helical") else tail


@dataclass
class Origin:
    """A row placed URDF's way, whatever the file's convention: T = Trans(xyz) Rz(yaw) Ry(pitch)
    Rx(roll) Motion(q), rpy = [roll, pitch, yaw] in radians (fixed-axis roll, pitch, yaw), and
    Motion(q) a rotation by q about `axis` (revolute), a translation by q along it (prismatic),
    both, the translation by pitch · q (helical), the identity (fixed). `axis`, a unit vector, is
    in the frame after the origin, the row's own frame, the URDF child link's, which is also the
    joint's frame, where the body after the joint is described and its wrench reported."""

    xyz: list  # [x, y, z]
    rpy: list  # [roll, pitch, yaw]
    axis: list  # unit [x, y, z], in the row's frame

    def transform(self, kind, q, lead=0.0):
        """The transform from the frame before the row to the frame after it, q its joint
        variable (unused by a fixed row), `lead` a helical joint's pitch, m/rad."""
        roll, pitch, yaw = self.rpy
        origin = trans(*self.xyz) @ rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)
        if kind == "revolute":
            return origin @ rot_axis(self.axis, q)
        if kind == "helical":
            return origin @ rot_axis(self.axis, q) @ trans(*(u * lead * q for u in self.axis))
        if kind == "prismatic":
            return origin @ trans(*(u * q for u in self.axis))
        return origin

    @property
    def joint_axis(self):
        """The joint's unit axis in the joint's frame, the row's own: `axis`."""
        return ca.DM(self.axis)

    def after_joint(self, kind):
        """The row's frame in the joint's frame: the identity, the two are one."""
        return ca.DM.eye(4)


@dataclass
class Row:
    """One row of the chain: its joint, its placement and the body it carries."""

    kind: str  # "revolute" | "prismatic" | "helical" | "fixed"
    placement: DH | Origin
    pitch: float = 0.0  # a helical joint's, m/rad
    viscous: float = 0.0
    coulomb: float = 0.0
    armature: float = 0.0
    body: Body | None = None

    def transform(self, q):
        """The transform from the frame before the row to the frame after it, as SX in the row's
        joint variable q (None for a fixed row)."""
        return self.placement.transform(self.kind, q, self.pitch)

    def after_joint(self):
        """The row's frame in its joint's frame, a constant 4x4 (the joint's frame in the row's
        is its inverse); the joint's frame is where its axis is given, through its origin."""
        return self.placement.after_joint(self.kind)

    def joint_twist(self):
        """The unit joint twist (angular; linear at the origin) in the coordinates of the row's
        frame (the frame after the row): the placement's axis through the joint frame's origin,
        carried through `after_joint`. Constant."""
        tail = ca.DM(self.after_joint())
        inverse_rotation = tail[0:3, 0:3].T
        axis = inverse_rotation @ self.placement.joint_axis
        if self.kind in ("revolute", "helical"):
            # The velocity at this frame's origin of a unit rotation about the axis through the
            # joint frame's origin, which is at −Rᵀ p here; a screw also advances along it.
            origin_before = inverse_rotation @ -tail[0:3, 3]
            return axis, ca.cross(origin_before, axis) + self.pitch * axis
        return ca.DM([0.0, 0.0, 0.0]), axis


@dataclass
class Description:
    name: str
    convention: str  # "standard" | "modified"
    gravity: list
    rows: list = field(default_factory=list)

    @property
    def dof(self):
        return sum(row.kind != "fixed" for row in self.rows)


def inertia_tensor(six):
    """[ixx, iyy, izz, ixy, ixz, iyz] as a symmetric 3x3 tensor."""
    ixx, iyy, izz, ixy, ixz, iyz = six
    return [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]


def shape_body(shape, link, convention):
    """A link given by its `shape` (the solid along the row's x axis) and its `density` (kg/m³)
    or `mass` (kg), as a Body: the textbook inertias of a uniform block, a hollow rectangular
    tube (the outer block less the hole, open ends), a cylinder or a thin rod about the
    centroid, which sits at `com` or mid-link (−length/2 on x in the standard convention, where
    the frame is at the link's far end; +length/2 in the modified one, and on an origin row,
    whose frames are on their joints)."""
    (kind, size), = shape.items()
    if kind == "rod":
        length, volume = float(size), 0.0
    else:
        length = float(size[0])

    def block(w, h):
        """(volume, [ixx, iyy, izz] per unit density) of a length × w × h block."""
        v = length * w * h
        return v, [v * (w * w + h * h) / 12, v * (length ** 2 + h * h) / 12, v * (length ** 2 + w * w) / 12]

    if kind == "box":
        volume, unit = block(float(size[1]), float(size[2]))
    elif kind == "tube":
        w, h, wall = (float(x) for x in size[1:])
        (v_out, i_out), (v_in, i_in) = block(w, h), block(w - 2 * wall, h - 2 * wall)
        volume, unit = v_out - v_in, [a - b for a, b in zip(i_out, i_in)]
    elif kind == "cylinder":
        r = float(size[1])
        volume = math.pi * r * r * length
        unit = [volume * r * r / 2, volume * (3 * r * r + length ** 2) / 12,
                volume * (3 * r * r + length ** 2) / 12]
    elif kind != "rod":
        raise ValueError(f"unknown shape {kind!r}")
    mass = float(link["mass"]) if "mass" in link else float(link["density"]) * volume
    if kind == "rod":
        diagonal = [0.0, mass * length ** 2 / 12, mass * length ** 2 / 12]
    else:
        diagonal = [i * mass / volume for i in unit]
    side = -0.5 if convention == "standard" else 0.5
    com = [float(c) for c in link["com"]] if "com" in link else [side * length, 0.0, 0.0]
    return Body(mass, com, inertia_tensor(diagonal + [0.0, 0.0, 0.0]))


DH_KEYS = ("a", "alpha", "d", "theta")


def placement(joint, convention, to_rad, path):
    """A `[[joints]]` row's placement: an `Origin` if it has `origin` or `axis` (`origin = {xyz,
    rpy}`, each optional, zeros by default, rpy in the file's angle unit; `axis` any non-zero
    vector, [0, 0, 1] by default, normalised here), else its DH parameters (zeros by default)."""
    if "origin" not in joint and "axis" not in joint:
        return DH(convention, a=float(joint.get("a", 0.0)), alpha=to_rad(joint.get("alpha", 0.0)),
                  d=float(joint.get("d", 0.0)), theta=to_rad(joint.get("theta", 0.0)))
    mixed = [key for key in DH_KEYS if key in joint]
    if mixed:
        raise ValueError(f"{path}: a row with origin/axis has DH parameters too: {mixed}")
    origin = joint.get("origin", {})
    axis = [float(u) for u in joint.get("axis", [0.0, 0.0, 1.0])]
    norm = math.hypot(*axis)
    if len(axis) != 3 or norm == 0.0:
        raise ValueError(f"{path}: axis {axis} is not a non-zero 3-vector")
    return Origin(xyz=[float(x) for x in origin.get("xyz", [0.0, 0.0, 0.0])],
                  rpy=[to_rad(r) for r in origin.get("rpy", [0.0, 0.0, 0.0])],
                  axis=[u / norm for u in axis])


def read_description(path):
    """Parses a robot description file (the subset of fields the dynamics depend on)."""
    with open(path, "rb") as file:
        doc = tomllib.load(file)
    # A file of origin rows alone gives no convention: it places DH rows only.
    convention = doc.get("convention", "modified")
    if convention not in ("standard", "modified"):
        raise ValueError(f"{path}: unknown convention {convention!r}")
    angles = doc.get("angles", "radians")
    if angles not in ("radians", "degrees"):
        raise ValueError(f"{path}: unknown angles {angles!r}")
    to_rad = math.radians if angles == "degrees" else float

    rows = []
    for joint in doc.get("joints", []):
        kind = joint["type"]
        if kind not in ("revolute", "prismatic", "helical", "fixed"):
            raise ValueError(f"{path}: unknown joint type {kind!r}")
        # m/rad whatever `angles` says, as eomgen reads it.
        pitch = float(joint["pitch"]) if kind == "helical" else 0.0
        friction = joint.get("friction", {})
        place = placement(joint, convention, to_rad, path)
        link = joint.get("link")
        body = None
        if link is not None and "shape" in link:
            # An origin row's frame is on its joint, as a modified DH row's is.
            body = shape_body(link["shape"], link,
                              "modified" if isinstance(place, Origin) else convention)
        elif link is not None:
            body = Body(float(link["mass"]), [float(c) for c in link["com"]],
                        inertia_tensor([float(i) for i in link["inertia"]]))
        rows.append(Row(
            kind=kind,
            placement=place,
            pitch=pitch,
            viscous=float(friction.get("viscous", 0.0)),
            coulomb=float(friction.get("coulomb", 0.0)),
            armature=float(joint.get("armature", 0.0)),
            body=body,
        ))
    gravity = [float(g) for g in doc.get("gravity", [0.0, -9.81, 0.0])]
    return Description(doc["name"], convention, gravity, rows)


# --------------------------------------------------------------------------------------------
# Kinematics


def rot_z(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, -s, 0, 0), ca.horzcat(s, c, 0, 0),
                      ca.horzcat(0, 0, 1, 0), ca.horzcat(0, 0, 0, 1))


def rot_x(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(1, 0, 0, 0), ca.horzcat(0, c, -s, 0),
                      ca.horzcat(0, s, c, 0), ca.horzcat(0, 0, 0, 1))


def rot_y(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, 0, s, 0), ca.horzcat(0, 1, 0, 0),
                      ca.horzcat(-s, 0, c, 0), ca.horzcat(0, 0, 0, 1))


def rot_axis(axis, angle):
    """The rotation by `angle` about the unit `axis`, as a 4x4 (Rodrigues: u uᵀ + cos (I − u uᵀ)
    + sin [u]×, which for a coordinate axis is exactly rot_x, rot_y or rot_z)."""
    c, s = ca.cos(angle), ca.sin(angle)
    u = ca.DM(axis)
    outer = u @ u.T
    cross = ca.DM([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    rotation = outer + c * (ca.DM.eye(3) - outer) + s * cross
    return ca.vertcat(ca.horzcat(rotation, ca.DM.zeros(3, 1)), ca.DM([[0.0, 0.0, 0.0, 1.0]]))


def trans(x, y, z):
    return ca.vertcat(ca.horzcat(1, 0, 0, x), ca.horzcat(0, 1, 0, y),
                      ca.horzcat(0, 0, 1, z), ca.horzcat(0, 0, 0, 1))


def row_transform(convention, a, alpha, d, theta):
    """The transform from the frame before a DH row to the frame after it."""
    if convention == "standard":
        return rot_z(theta) @ trans(0, 0, d) @ trans(a, 0, 0) @ rot_x(alpha)
    return rot_x(alpha) @ trans(a, 0, 0) @ rot_z(theta) @ trans(0, 0, d)


def row_transforms(description, q):
    """Each row with the index of its joint variable (None for a fixed row) and its transform
    from the frame before it, as SX in the joint variables q."""
    j = 0
    for row in description.rows:
        joint = None if row.kind == "fixed" else j
        if joint is not None:
            j += 1
        yield row, joint, row.transform(None if joint is None else q[joint])


def frames(description, q):
    """The base-frame transform of the frame after each row, as SX in the joint variables q."""
    transform = ca.SX.eye(4)
    result = []
    for _, _, step in row_transforms(description, q):
        transform = transform @ step
        result.append(transform)
    return result


def time_derivative(expr, q, qd):
    """d/dt of an expression in q along the joint velocities qd (same shape as expr)."""
    flat = ca.vec(expr)
    return ca.reshape(ca.jacobian(flat, q) @ qd, expr.shape[0], expr.shape[1])


def angular_velocity(rotation, q, qd):
    """ω in base coordinates, from the skew-symmetric part of Ṙ Rᵀ."""
    omega = time_derivative(rotation, q, qd) @ rotation.T
    skew = 0.5 * (omega - omega.T)
    return ca.vertcat(skew[2, 1], skew[0, 2], skew[1, 0])


# --------------------------------------------------------------------------------------------
# Dynamics


def energies(description, q, qd):
    """Kinetic and potential energy of the chain as SX in q, qd."""
    kinetic = ca.SX(0)
    potential = ca.SX(0)
    gravity = ca.DM(description.gravity)
    joint_rows = [row for row in description.rows if row.kind != "fixed"]
    for row, transform in zip(description.rows, frames(description, q)):
        if row.body is None:
            continue
        rotation = transform[0:3, 0:3]
        position = transform[0:3, 3] + rotation @ ca.DM(row.body.com)
        velocity = ca.jacobian(position, q) @ qd
        omega = angular_velocity(rotation, q, qd)
        inertia = rotation @ ca.DM(row.body.inertia) @ rotation.T
        kinetic += 0.5 * row.body.mass * ca.dot(velocity, velocity)
        kinetic += 0.5 * ca.dot(omega, inertia @ omega)
        potential -= row.body.mass * ca.dot(gravity, position)
    for j, row in enumerate(joint_rows):
        kinetic += 0.5 * row.armature * qd[j] ** 2
    return kinetic, potential


def regressor(description, q, qd, qdd):
    """Y = ∂τ/∂π (N x 13N) by automatic differentiation of a Lagrangian whose bodies are the
    standard parameters π, symbolic: per joint, in its joint frame (`Row.after_joint`: a
    modified DH row's and an origin row's own frame; a standard DH row's frame before the factors
    after the joint's, z along the joint's axis), XX XY XZ YY YZ ZZ (the inertia about the frame's origin), MX MY MZ (mass times
    centre of mass), M, then the joint's IA, FV, FC.
    The bodies' kinetic energy about the frame's origin o: ½ m v_o² + v_o · (ω × R h) +
    ½ ωᵀ R Ī Rᵀ ω; their potential −g · (m o + R h). τ is linear in π, so Y has none of it."""
    n = description.dof
    pi = ca.SX.sym("pi", 13 * n)
    gravity = ca.DM(description.gravity)
    kinetic, potential, friction = ca.SX(0), ca.SX(0), []
    j = 0
    for row, transform in zip(description.rows, frames(description, q)):
        if row.kind == "fixed":
            continue
        p = pi[13 * j:13 * j + 13]
        tail = ca.DM(row.after_joint())
        joint_frame = transform @ ca.inv(tail)
        rotation, origin = joint_frame[0:3, 0:3], joint_frame[0:3, 3]
        inertia = ca.vertcat(ca.horzcat(p[0], p[1], p[2]), ca.horzcat(p[1], p[3], p[4]),
                             ca.horzcat(p[2], p[4], p[5]))
        h, m = rotation @ p[6:9], p[9]
        velocity = ca.jacobian(origin, q) @ qd
        omega = angular_velocity(rotation, q, qd)
        kinetic += 0.5 * m * ca.dot(velocity, velocity) + ca.dot(velocity, ca.cross(omega, h))
        kinetic += 0.5 * ca.dot(omega, rotation @ inertia @ rotation.T @ omega)
        kinetic += 0.5 * p[10] * qd[j] ** 2
        potential -= m * ca.dot(gravity, origin) + ca.dot(gravity, h)
        friction.append(p[11] * qd[j] + p[12] * ca.sign(qd[j]))
        j += 1
    dT_dqd = ca.gradient(kinetic, qd)
    tau = ca.jacobian(dT_dqd, qd) @ qdd + ca.jacobian(dT_dqd, q) @ qd - ca.gradient(kinetic, q) \
        + ca.gradient(potential, q) + (_vec(friction) if friction else ca.SX.zeros(0, 1))
    return ca.jacobian(tau, pi)


def build_function(description):
    """One casadi.Function (q, qd, qdd, tool_wrench) -> (pose, J, M, C qd, g, tau, …) for a
    description."""
    n = description.dof
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n)
    load = ca.SX.sym("tool_wrench", 6)
    kinetic, potential = energies(description, q, qd)

    # Lagrange: d/dt(∂T/∂q̇) − ∂T/∂q + ∂V/∂q = τ − friction.
    dT_dqd = ca.gradient(kinetic, qd)
    mass_matrix = ca.jacobian(dT_dqd, qd)
    coriolis = ca.jacobian(dT_dqd, q) @ qd - ca.gradient(kinetic, q)
    gravity = ca.gradient(potential, q)
    joint_rows = [row for row in description.rows if row.kind != "fixed"]
    viscous = ca.DM([row.viscous for row in joint_rows])
    coulomb = ca.DM([row.coulomb for row in joint_rows])
    friction = viscous * qd + coulomb * ca.sign(qd)
    tau = mass_matrix @ qdd + coriolis + gravity + friction

    tool = frames(description, q)[-1] if description.rows else ca.SX.eye(4)
    x, y = tool[0, 3], tool[1, 3]
    pose = ca.vertcat(x, y, ca.atan2(tool[1, 0], tool[0, 0]))
    # ω of the tool frame is linear in q̇: its Jacobian rows are ∂ω/∂q̇.
    omega = angular_velocity(tool[0:3, 0:3], q, qd)
    jacobian = ca.vertcat(ca.jacobian(ca.vertcat(x, y), q), ca.jacobian(omega[2], qd))
    jacobian6 = ca.vertcat(ca.jacobian(tool[0:3, 3], q), ca.jacobian(omega, qd))

    # J̇ q̇ = ∂(J q̇)/∂q q̇: the tool's acceleration with the joints not accelerating.
    jacobian_dot_qd = ca.jacobian(jacobian @ qd, q) @ qd
    jacobian6_dot_qd = ca.jacobian(jacobian6 @ qd, q) @ qd

    # The load resisted: the power it puts in is ω · m + v · f, so its torques are Jᵀ w.
    tau_loaded = tau - jacobian6.T @ load

    # The derivatives by automatic differentiation: of τ, and of q̈ = M⁻¹ (τ − bias) with the
    # third input read as τ (as the tests call forward dynamics).
    tau_derivatives = ca.vertcat(ca.jacobian(tau, q), ca.jacobian(tau, qd))
    accelerations = ca.solve(mass_matrix, qdd - (coriolis + gravity + friction))
    fd_derivatives = ca.vertcat(ca.jacobian(accelerations, q), ca.jacobian(accelerations, qd),
                                ca.jacobian(accelerations, qdd))

    # The joint wrenches from the Newton–Euler force pass (the Lagrangian has no reactions).
    _, wrenches = _newton_euler_passes(description, q, qd, qdd, with_gravity=True)
    _, wrenches_loaded = _newton_euler_passes(description, q, qd, qdd, with_gravity=True,
                                              load=(tool, load))
    return ca.Function("eom", [q, qd, qdd, load],
                       [pose, jacobian, mass_matrix, coriolis, gravity, tau, tool, jacobian6,
                        jacobian_dot_qd, jacobian6_dot_qd, wrenches, tau_loaded, wrenches_loaded, tau_derivatives, fd_derivatives,
                        regressor(description, q, qd, qdd)],
                       ["q", "qd", "qdd", "tool_wrench"],
                       ["tool_pose", "jacobian", "mass_matrix", "coriolis", "gravity", "tau",
                        "tool_transform", "jacobian6", "jacobian_dot_qd", "jacobian6_dot_qd",
                        "joint_wrenches", "tau_loaded",
                        "joint_wrenches_loaded", "inverse_dynamics_derivatives",
                        "forward_dynamics_derivatives", "regressor"])


def inverse_dynamics_function(eom, name):
    """The τ output of `eom` alone, as a Function named `name`."""
    q, qd, qdd = ca.SX.sym("q", eom.size1_in(0)), ca.SX.sym("qd", eom.size1_in(1)), \
        ca.SX.sym("qdd", eom.size1_in(2))
    tau = eom(q=q, qd=qd, qdd=qdd)["tau"]
    return ca.Function(name, [q, qd, qdd], [tau], ["q", "qd", "qdd"], ["tau"])


# --------------------------------------------------------------------------------------------
# Batch evaluation


# The outputs that are column vectors (written as flat lists); the others are matrices (rows).
COLUMNS = ("tool_pose", "jacobian_dot_qd", "jacobian6_dot_qd", "coriolis", "gravity", "tau",
           "tau_loaded")


def evaluate_case(eom, states):
    """Every output of `eom` at every state, by one call of its map over the states (the same
    arithmetic as one call per state, in a fraction of the time)."""
    if not states:
        return []
    count = len(states)
    inputs = {name: ca.DM([state[name] for state in states]).T if eom.size1_in(0) else
              ca.DM.zeros(0, count) for name in ("q", "qd", "qdd")}
    inputs["tool_wrench"] = ca.DM([state.get("tool_wrench", [0.0] * 6) for state in states]).T
    out = eom.map(count)(**inputs)
    results = [{} for _ in states]
    for name in eom.name_out():
        stacked = out[name].full()  # the states' values side by side
        width = stacked.shape[1] // count
        for k, result in enumerate(results):
            block = stacked[:, k * width:(k + 1) * width]
            result[name] = block.ravel().tolist() if name in COLUMNS else block.tolist()
    return results


def export_c(eom, description_path, index, directory):
    """Writes `<stem>_inverse_dynamics.c/.h` (C identifiers from the file name) to directory."""
    stem = re.sub(r"\W", "_", Path(description_path).stem)
    name = f"{stem}_{index}_inverse_dynamics" if stem[:1].isalpha() else f"c{index}_inverse_dynamics"
    generator = ca.CodeGenerator(f"{name}.c", {"with_header": True})
    generator.add(inverse_dynamics_function(eom, name))
    generator.generate(str(directory) + "/")


# --------------------------------------------------------------------------------------------
# Newton–Euler in SX (the benchmarks' faster CasADi form)


def _vec(values):
    return ca.vertcat(*values)


def _wrench_before(transform, wrench):
    """A wrench (n about the origin, f) in the coordinates of the frame `transform` leads to,
    in the coordinates of the frame it starts from, about that frame's origin:
    Xᵀ f = (R n + p × R f, R f)."""
    rotation, offset = transform[0:3, 0:3], transform[0:3, 3]
    f_before = rotation @ wrench[1]
    return rotation @ wrench[0] + ca.cross(offset, f_before), f_before


def _newton_euler_passes(description, q, qd, qdd, with_gravity, load=None):
    """The recursive Newton–Euler algorithm (spatial vectors, Featherstone's convention, each
    body in the frame after its row) as SX in q, qd, qdd: the rigid-body joint torques, and each
    joint's wrench [fx, fy, fz, mx, my, mz] (what the body before it exerts on the body after
    it) at the origin of the joint's frame (`Row.after_joint`), in its axes. `load`, `(tool,
    wrench)`, is a wrench on the robot at the tool (the frame after the last row, `tool` its 4x4
    in the base), base axes: the last body need not be pushed by it."""
    n = description.dof
    zero = ca.SX.zeros(3, 1)
    omega, velocity = zero, zero
    gravity = ca.DM(description.gravity) if with_gravity else ca.DM.zeros(3, 1)
    # The base accelerates upwards: gravity enters as the base's spatial acceleration.
    alpha, accel = zero, -gravity
    bodies = []
    for row, j, transform in row_transforms(description, q):
        rotation_t = transform[0:3, 0:3].T  # frame i-1 coordinates → frame i coordinates
        offset = transform[0:3, 3]  # origin of frame i in frame i-1
        # Spatial motion transform: (ω, v) → (Eω, E(v − p × ω)).
        omega, velocity = rotation_t @ omega, rotation_t @ (velocity - ca.cross(offset, omega))
        alpha, accel = rotation_t @ alpha, rotation_t @ (accel - ca.cross(offset, alpha))
        joint = None
        if j is not None:
            s_ang, s_lin = row.joint_twist()
            v_ang, v_lin = s_ang * qd[j], s_lin * qd[j]
            omega, velocity = omega + v_ang, velocity + v_lin
            # a += S q̈ + v ×ₘ (S q̇)
            alpha = alpha + s_ang * qdd[j] + ca.cross(omega, v_ang)
            accel = accel + s_lin * qdd[j] + ca.cross(omega, v_lin) + ca.cross(velocity, v_ang)
            joint = (j, s_ang, s_lin)
        force = (zero, zero)
        if row.body is not None:
            m = row.body.mass
            c = ca.DM(row.body.com)
            h = m * c
            # Rotational inertia about the frame's origin.
            inertia = ca.DM(row.body.inertia) + m * (float(ca.dot(c, c)) * ca.DM.eye(3) - c @ c.T)

            def apply(w, v):
                return inertia @ w + ca.cross(h, v), m * v - ca.cross(h, w)

            ia_n, ia_f = apply(alpha, accel)
            iv_n, iv_f = apply(omega, velocity)
            # f = I a + v ×* I v
            force = (ia_n + ca.cross(omega, iv_n) + ca.cross(velocity, iv_f),
                     ia_f + ca.cross(omega, iv_f))
        bodies.append((row, transform, joint, force))

    if load is not None and bodies:
        tool, wrench = load
        to_tool = tool[0:3, 0:3].T
        row, transform, joint, (n_last, f_last) = bodies[-1]
        bodies[-1] = (row, transform, joint, (n_last - to_tool @ wrench[3:6], f_last - to_tool @ wrench[0:3]))
    tau = [ca.SX(0)] * n
    wrenches = [None] * n
    carried = (zero, zero)
    for row, transform, joint, force in reversed(bodies):
        n_i, f_i = force[0] + carried[0], force[1] + carried[1]
        if joint is not None:
            k, s_ang, s_lin = joint
            tau[k] = ca.dot(s_ang, n_i) + ca.dot(s_lin, f_i)
            n_joint, f_joint = _wrench_before(row.after_joint(), (n_i, f_i))
            wrenches[k] = ca.horzcat(f_joint.T, n_joint.T)
        carried = _wrench_before(transform, (n_i, f_i))
    return _vec(tau), (ca.vertcat(*wrenches) if n else ca.SX.zeros(0, 6))


def newton_euler(description, q, qd, qdd, with_gravity=True, with_friction=True):
    """Joint torques by the recursive Newton–Euler algorithm ([`_newton_euler_passes`]), armature
    and (unless `with_friction` is false) friction included, as SX in q, qd, qdd."""
    tau, _ = _newton_euler_passes(description, q, qd, qdd, with_gravity)
    joint_rows = [row for row in description.rows if row.kind != "fixed"]
    tau = tau + ca.DM([row.armature for row in joint_rows]) * qdd
    if with_friction:
        tau = tau + ca.DM([row.viscous for row in joint_rows]) * qd \
            + ca.DM([row.coulomb for row in joint_rows]) * ca.sign(qd)
    return tau


def bench_functions(description, derivatives):
    """The benchmarks' CasADi functions of a description: (function, form, Function); with
    `derivatives`, those of the dynamics' derivatives too."""
    n = description.dof
    name = description.name
    q, qd, qdd, tau_in = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd", "tau"))
    eom = build_function(description)
    ad = eom(q=q, qd=qd, qdd=qdd)
    ne_tau = newton_euler(description, q, qd, qdd)
    zeros = ca.SX.zeros(n, 1)
    ne_coriolis = newton_euler(description, q, qd, zeros, with_gravity=False, with_friction=False)
    ne_gravity = newton_euler(description, q, zeros, zeros, with_friction=False)
    ne_mass = ca.jacobian(newton_euler(description, q, zeros, qdd, with_gravity=False,
                                       with_friction=False), qdd)
    ne_forward = ca.solve(ne_mass, tau_in - newton_euler(description, q, qd, zeros))
    table = [
        ("tool_pose", "ad", [q], ad["tool_pose"]),
        ("jacobian", "ad", [q], ad["jacobian"]),
        ("mass_matrix", "ad", [q], ad["mass_matrix"]),
        ("gravity", "ad", [q], ad["gravity"]),
        ("inverse_dynamics", "ad", [q, qd, qdd], ad["tau"]),
        ("mass_matrix", "ne", [q], ne_mass),
        ("coriolis", "ne", [q, qd], ne_coriolis),
        ("gravity", "ne", [q], ne_gravity),
        ("inverse_dynamics", "ne", [q, qd, qdd], ne_tau),
        ("forward_dynamics", "ne", [q, qd, tau_in], ne_forward),
    ]
    if derivatives:
        table += [
            ("inverse_dynamics_derivatives", "ne", [q, qd, qdd], ca.jacobian(ne_tau, ca.vertcat(q, qd))),
            ("forward_dynamics_derivatives", "ne", [q, qd, tau_in],
             ca.jacobian(ne_forward, ca.vertcat(q, qd, tau_in))),
        ]
    result = []
    for function, form, inputs, output in table:
        # Inputs the expression does not use are still inputs: the calling convention is fixed.
        result.append((function, form, ca.Function(f"{name}_{function}_{form}", inputs,
                                                   [ca.densify(output)], {"cse": True})))
    return result


def export_bench(paths, directory, derivatives):
    """Writes `<C identifier>.c/.h` of each function of each description for the benchmarks
    (the derivatives too for the names in `derivatives`), and prints one line per function:
    `<name> <function> <form> <C identifier> <inputs> <output length>`."""
    directory.mkdir(parents=True, exist_ok=True)
    for path in paths:
        description = read_description(path)
        for function, form, f in bench_functions(description, description.name in derivatives):
            generator = ca.CodeGenerator(f"{f.name()}.c", {"with_header": True})
            generator.add(f)
            generator.generate(str(directory) + "/")
            print(description.name, function, form, f.name(), f.n_in(), f.nnz_out(0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--export-c", metavar="DIR", type=Path,
                        help="also write CasADi-generated C of each case's inverse dynamics")
    parser.add_argument("--export-bench", metavar="DIR", type=Path,
                        help="write the benchmarks' C of the DESCRIPTIONs given (no stdin/stdout JSON)")
    parser.add_argument("--derivatives", metavar="NAMES", default="",
                        help="with --export-bench: the comma-separated names of the descriptions "
                             "whose derivatives to export too")
    parser.add_argument("descriptions", nargs="*", type=Path,
                        help="with --export-bench: the description files")
    args = parser.parse_args()
    if args.export_bench:
        export_bench(args.descriptions, args.export_bench, set(filter(None, args.derivatives.split(","))))
        return
    request = json.load(sys.stdin)
    if args.export_c:
        args.export_c.mkdir(parents=True, exist_ok=True)
    results = []
    for index, case in enumerate(request["cases"]):
        description = read_description(case["description"])
        eom = build_function(description)
        results.append(evaluate_case(eom, case["states"]))
        if args.export_c:
            export_c(eom, case["description"], index, args.export_c)
    json.dump({"results": results}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
