// Pinocchio's RNEA, CRBA and ABA and the analytical derivatives of RNEA and ABA behind a C
// interface, for eomgen's benchmarks and its cross-check (src/lib.rs). The chain comes from Rust as joints (revolute about their z axis or
// prismatic along it, each placed in its parent joint's frame) and bodies (placed in their joint's
// frame); the algorithms are Pinocchio's own, header-only, on its generic joint-model variant.
#include <cstddef>
#include <exception>
#include <string>

#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

extern "C" {

// The layout of `Joint` and `Body` in src/lib.rs.
struct EomgenPinJoint {
  int prismatic;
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

struct Chain {
  pinocchio::Model model;
  pinocchio::Data data;
  explicit Chain(pinocchio::Model built) : model(std::move(built)), data(model) {}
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

}  // namespace

extern "C" {

// A new chain, or null if Pinocchio rejects it.
void* eomgen_pin_new(std::size_t n_joints, const EomgenPinJoint* joints, std::size_t n_bodies,
                     const EomgenPinBody* bodies, const double gravity[3]) {
  try {
    pinocchio::Model model;
    model.gravity.linear(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
    pinocchio::JointIndex parent = 0;
    for (std::size_t i = 0; i < n_joints; ++i) {
      const EomgenPinJoint& joint = joints[i];
      const pinocchio::SE3 where = placement(joint.rotation, joint.translation);
      const std::string name = "joint" + std::to_string(i + 1);
      parent = joint.prismatic ? model.addJoint(parent, pinocchio::JointModelPZ(), where, name)
                               : model.addJoint(parent, pinocchio::JointModelRZ(), where, name);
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

}  // extern "C"
