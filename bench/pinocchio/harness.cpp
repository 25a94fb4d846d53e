// Pinocchio's RNEA, CRBA and ABA and the analytical derivatives of RNEA and ABA behind a C
// interface, for eomgen's benchmarks and its cross-check (src/lib.rs), and the tool frame's pose
// and Jacobian, and the joints' wrenches. The chain comes from Rust as joints (revolute about an
// axis through their frame's origin, prismatic along it or helical, a screw about it; each placed
// in its parent joint's frame), bodies (placed in their joint's frame) and the tool frame (placed
// in the last joint's); the algorithms are Pinocchio's own, header-only, on its generic
// joint-model variant (of the kinds of joint a chain has, `SerialJoints`).
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

extern "C" {

// The layout of `Joint` and `Body` in src/lib.rs.
struct EomgenPinJoint {
  int kind;            // 0 revolute, 1 prismatic, 2 helical
  double pitch;        // a helical joint's, m/rad
  double axis[3];      // unit, in the joint's frame
  double rotation[9];  // row-major
  double translation[3];
  double armature;
};

struct EomgenPinBody {
  std::size_t joint;  // 1 for the first joint
  double rotation[9];
  double translation[3];
  double mass;
  double com[3];
  double inertia[6];  // ixx, iyy, izz, ixy, ixz, iyz about the centre of mass
};

}  // extern "C"

namespace {

// The joints of eomgen's chains as a joint collection of Pinocchio's: revolute, prismatic and
// helical, about a coordinate axis or any other, and the mimic joint, which Pinocchio's `Model`
// and `Data` look for in every collection. Its algorithms are the same templates on the default
// collection's twenty-five kinds (free-flyer, spherical, planar, composite, …); instantiated
// for these thirteen, the harness compiles in half the time and memory (58 s and 2.8 GB against
// 121 s and 5.2 GB, g++ -O3, the two side by side; BENCHMARKS.md §18).
//
// The kinds are listed once, for the variant of the joint models (PART = Model) and for that of
// their data (PART = Data), so that the two cannot disagree.
#define EOMGEN_SERIAL_JOINTS(PART)                                                          \
  pinocchio::Joint##PART##RevoluteTpl<Scalar, Options, 0>,                                  \
  pinocchio::Joint##PART##RevoluteTpl<Scalar, Options, 1>,                                  \
  pinocchio::Joint##PART##RevoluteTpl<Scalar, Options, 2>,                                  \
  pinocchio::Joint##PART##RevoluteUnalignedTpl<Scalar, Options>,                            \
  pinocchio::Joint##PART##PrismaticTpl<Scalar, Options, 0>,                                 \
  pinocchio::Joint##PART##PrismaticTpl<Scalar, Options, 1>,                                 \
  pinocchio::Joint##PART##PrismaticTpl<Scalar, Options, 2>,                                 \
  pinocchio::Joint##PART##PrismaticUnalignedTpl<Scalar, Options>,                           \
  pinocchio::Joint##PART##HelicalTpl<Scalar, Options, 0>,                                   \
  pinocchio::Joint##PART##HelicalTpl<Scalar, Options, 1>,                                   \
  pinocchio::Joint##PART##HelicalTpl<Scalar, Options, 2>,                                   \
  pinocchio::Joint##PART##HelicalUnalignedTpl<Scalar, Options>,                             \
  boost::recursive_wrapper<pinocchio::Joint##PART##MimicTpl<Scalar, Options, SerialJoints>>

template<typename S, int O>
struct SerialJoints {
  typedef S Scalar;
  static constexpr int Options = O;
  typedef boost::variant<EOMGEN_SERIAL_JOINTS(Model)> JointModelVariant;
  typedef boost::variant<EOMGEN_SERIAL_JOINTS(Data)> JointDataVariant;
};

#undef EOMGEN_SERIAL_JOINTS

using Model = pinocchio::ModelTpl<double, 0, SerialJoints>;
using Data = pinocchio::DataTpl<double, 0, SerialJoints>;
using JointModel = pinocchio::JointModelTpl<double, 0, SerialJoints>;

struct Chain {
  Model model;
  Data data;
  explicit Chain(Model built) : model(std::move(built)), data(model) {}
};

pinocchio::SE3 placement(const double rotation[9], const double translation[3]) {
  Eigen::Matrix3d r;
  r << rotation[0], rotation[1], rotation[2], rotation[3], rotation[4], rotation[5], rotation[6],
      rotation[7], rotation[8];
  return pinocchio::SE3(r, Eigen::Vector3d(translation[0], translation[1], translation[2]));
}

using Vector = Eigen::Map<const Eigen::VectorXd>;
using RowMajor = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// `to` (n × n, row-major) = the symmetric matrix whose upper triangle `upper` holds.
void symmetric_from_upper(const Eigen::MatrixXd& upper, Eigen::Index n, double* to) {
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      to[i * n + j] = i <= j ? upper(i, j) : upper(j, i);
    }
  }
}

// The joint's model: about or along a coordinate axis, Pinocchio's specialised joints (RX, PY,
// HZ, …); about any other axis, its unaligned ones.
JointModel joint_model(const EomgenPinJoint& joint) {
  const Eigen::Vector3d axis(joint.axis[0], joint.axis[1], joint.axis[2]);
  const double pitch = joint.pitch;
  for (int k = 0; k < 3; ++k) {
    if (axis == Eigen::Vector3d::Unit(k)) {
      switch (3 * joint.kind + k) {
        case 0: return pinocchio::JointModelRX();
        case 1: return pinocchio::JointModelRY();
        case 2: return pinocchio::JointModelRZ();
        case 3: return pinocchio::JointModelPX();
        case 4: return pinocchio::JointModelPY();
        case 5: return pinocchio::JointModelPZ();
        case 6: return pinocchio::JointModelHX(pitch);
        case 7: return pinocchio::JointModelHY(pitch);
        case 8: return pinocchio::JointModelHZ(pitch);
        default: break;
      }
    }
  }
  switch (joint.kind) {
    case 0: return pinocchio::JointModelRevoluteUnaligned(axis);
    case 1: return pinocchio::JointModelPrismaticUnaligned(axis);
    case 2: return pinocchio::JointModelHelicalUnaligned(axis, pitch);
    default: throw std::invalid_argument("unknown joint kind");
  }
}

}  // namespace

extern "C" {

// A new chain, or null if Pinocchio rejects it.
void* eomgen_pin_new(std::size_t n_joints, const EomgenPinJoint* joints, std::size_t n_bodies,
                     const EomgenPinBody* bodies, const double gravity[3],
                     const double tool_rotation[9], const double tool_translation[3]) {
  try {
    Model model;
    model.gravity.linear(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
    pinocchio::JointIndex parent = 0;
    for (std::size_t i = 0; i < n_joints; ++i) {
      const EomgenPinJoint& joint = joints[i];
      const pinocchio::SE3 where = placement(joint.rotation, joint.translation);
      const std::string name = "joint" + std::to_string(i + 1);
      parent = model.addJoint(parent, joint_model(joint), where, name);
      model.armature[static_cast<Eigen::Index>(i)] = joint.armature;
    }
    for (std::size_t i = 0; i < n_bodies; ++i) {
      const EomgenPinBody& body = bodies[i];
      Eigen::Matrix3d inertia;
      inertia << body.inertia[0], body.inertia[3], body.inertia[4], body.inertia[3], body.inertia[1],
          body.inertia[5], body.inertia[4], body.inertia[5], body.inertia[2];
      const pinocchio::Inertia y(body.mass, Eigen::Vector3d(body.com[0], body.com[1], body.com[2]),
                                 pinocchio::Symmetric3(inertia));
      model.appendBodyToJoint(body.joint, y, placement(body.rotation, body.translation));
    }
    // The tool frame, the model's last: an operational frame on the last joint.
    model.addFrame(pinocchio::Frame("tool", parent, placement(tool_rotation, tool_translation),
                                    pinocchio::OP_FRAME));
    return new Chain(std::move(model));
  } catch (const std::exception&) {
    return nullptr;
  }
}

void eomgen_pin_free(void* chain) { delete static_cast<Chain*>(chain); }

// tau = RNEA(q, v, a), without friction (Pinocchio's RNEA has none), with armature.
void eomgen_pin_rnea(void* handle, const double* q, const double* v, const double* a, double* tau) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::rnea(chain.model, chain.data, Vector(q, n), Vector(v, n), Vector(a, n));
  Eigen::Map<Eigen::VectorXd>(tau, n) = chain.data.tau;
}

// M(q), row-major, both triangles (CRBA fills the upper one), with armature.
void eomgen_pin_crba(void* handle, const double* q, double* m) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::crba(chain.model, chain.data, Vector(q, n));
  symmetric_from_upper(chain.data.M, n, m);
}

// a = ABA(q, v, tau), without friction, with armature.
void eomgen_pin_aba(void* handle, const double* q, const double* v, const double* tau, double* a) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::aba(chain.model, chain.data, Vector(q, n), Vector(v, n), Vector(tau, n));
  Eigen::Map<Eigen::VectorXd>(a, n) = chain.data.ddq;
}

// ∂τ/∂q and ∂τ/∂v of RNEA(q, v, a), row-major (row i, column j = ∂τ_i/∂q_j), without friction,
// with armature.
void eomgen_pin_rnea_derivatives(void* handle, const double* q, const double* v, const double* a,
                                 double* dtau_dq, double* dtau_dv) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::computeRNEADerivatives(chain.model, chain.data, Vector(q, n), Vector(v, n),
                                    Vector(a, n));
  RowMajor(dtau_dq, n, n) = chain.data.dtau_dq;
  RowMajor(dtau_dv, n, n) = chain.data.dtau_dv;
}

// ∂a/∂q, ∂a/∂v and ∂a/∂τ = M⁻¹ of a = ABA(q, v, tau), row-major (row i, column j = ∂a_i/∂q_j),
// without friction, with armature. Pinocchio documents only the upper triangle of `data.Minv`
// as filled, so M⁻¹ is written from it.
void eomgen_pin_aba_derivatives(void* handle, const double* q, const double* v, const double* tau,
                                double* da_dq, double* da_dv, double* minv) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::computeABADerivatives(chain.model, chain.data, Vector(q, n), Vector(v, n),
                                   Vector(tau, n));
  RowMajor(da_dq, n, n) = chain.data.ddq_dq;
  RowMajor(da_dv, n, n) = chain.data.ddq_dv;
  symmetric_from_upper(chain.data.Minv, n, minv);
}

// The tool frame's pose in the base frame (rotation row-major, translation in m) and its
// geometric Jacobian, 6 × n row-major: rows vx, vy, vz of its origin, then ωx, ωy, ωz, in the
// base frame's axes (Pinocchio's LOCAL_WORLD_ALIGNED).
void eomgen_pin_tool(void* handle, const double* q, double* rotation, double* translation,
                     double* jacobian) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  const auto tool = static_cast<pinocchio::FrameIndex>(chain.model.nframes - 1);
  Eigen::Matrix<double, 6, Eigen::Dynamic> j = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n);
  pinocchio::computeFrameJacobian(chain.model, chain.data, Vector(q, n), tool,
                                  pinocchio::LOCAL_WORLD_ALIGNED, j);
  pinocchio::updateFramePlacement(chain.model, chain.data, tool);
  const pinocchio::SE3& pose = chain.data.oMf[tool];
  for (int r = 0; r < 3; ++r) {
    translation[r] = pose.translation()[r];
    for (int c = 0; c < 3; ++c) {
      rotation[3 * r + c] = pose.rotation()(r, c);
    }
  }
  RowMajor(jacobian, 6, n) = j;
}

// The wrench each joint transmits after RNEA(q, v, a), 6 × n row-major: per joint, the force
// [fx, fy, fz] (N) and the moment [mx, my, mz] (N·m) that the body before it exerts on the body
// after it, about the origin of the joint's frame and in its axes (`data.f`), armature and
// friction not included.
void eomgen_pin_joint_wrenches(void* handle, const double* q, const double* v, const double* a,
                               double* wrenches) {
  Chain& chain = *static_cast<Chain*>(handle);
  const Eigen::Index n = chain.model.nv;
  pinocchio::rnea(chain.model, chain.data, Vector(q, n), Vector(v, n), Vector(a, n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const pinocchio::Force& f = chain.data.f[static_cast<std::size_t>(i + 1)];
    for (int r = 0; r < 3; ++r) {
      wrenches[6 * i + r] = f.linear()[r];
      wrenches[6 * i + 3 + r] = f.angular()[r];
    }
  }
}

}  // extern "C"
