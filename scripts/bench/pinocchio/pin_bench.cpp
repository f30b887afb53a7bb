// Pinocchio, timed the way `linklab bench` times LinkLab (crates/cli/src/bench.rs), on the DH
// arms of the reference data (robots.hpp, written by gen_robots.py from tests/fixtures/rtb-cases.json).
// Built and run by scripts/bench/pinocchio.sh, which puts the two side by side.
//
// Each arm is made a pinocchio::Model straight from its DH table, checked against the reference
// cases (tool pose, jacob0, rne with friction, M, forward dynamics), then these are timed, with
// the names `linklab bench` prints:
//   fk           forwardKinematics(q), then the tool pose oMi[n] * (S_n * tool)
//   fk_jacobian  computeFrameJacobian(q) of the tool frame, LOCAL_WORLD_ALIGNED (rtb's jacob0)
//   rne          rnea(q, qd, qdd) + armature (Pinocchio's own) + friction (added here, as
//                LinkLab's rne with the model's friction: G^2 B qd + |G| Tc)
//   inertia      crba(q), then its upper triangle copied to the lower one (the full M)
//   aba          aba(q, qd, tau) (LinkLab's bench has no such operation)
// The protocol is `linklab bench`'s: a pool of 256 configurations within the joint limits and
// 256 joint-rate vectors uniform in [-1, 1) from the same SplitMix64 generator and seed (42),
// so both sides cycle through the same numbers; rne takes qd = rates[k], qdd = rates[k + 1].
// A batch runs enough calls to last over 1 ms (doubling from 1); 41 batches; the median and the
// minimum of the per-call times. Output: JSON lines on stdout.
//
// Models (conventions of the reference data):
//   standard DH  A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha): joint i sits at S_{i-1} * Rz(offset)
//                (prismatic: S_{i-1} * Rz(theta) Tz(offset)), and S_i = Tz(d) Tx(a) Rx(alpha)
//                (prismatic: Tx(a) Rx(alpha)) takes the joint frame to link frame {i};
//   modified DH  A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d): joint i sits at
//                S_{i-1} * Rx(alpha) Tx(a) Tz(d) Rz(offset) (prismatic: Rx Tx Rz(theta) Tz(offset)),
//                and S_i = identity;
//   S_0 = base, the tool frame is S_n * tool on the last joint. Each link's inertia (in {i}) is
//   placed on its joint with S_i; the reflected motor inertia G^2 Jm goes into model.armature.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "robots.hpp"

using namespace pinocchio;
typedef Eigen::VectorXd Vec;
typedef Eigen::Matrix4d M4;

// The same as `linklab bench`: crates/cli/src/bench.rs and crates/kin/src/rng.rs.
static const int POOL = 256;
static const int BATCHES = 41;
static const uint64_t SEED = 42;

struct SplitMix64 {
  uint64_t s;
  explicit SplitMix64(uint64_t seed) : s(seed) {}
  uint64_t next_u64() {
    s += 0x9E3779B97F4A7C15ull;
    uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double next_f64() { return double(next_u64() >> 11) * (1.0 / double(1ull << 53)); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * next_f64(); }
};

// Keeps the compiler from dropping a result or hoisting work out of a loop (as std::hint::black_box).
template <class T> static inline void escape(T* p) { asm volatile("" : : "g"(p) : "memory"); }

static M4 rot_x(double a) { M4 T = M4::Identity(); double c = std::cos(a), s = std::sin(a);
  T(1, 1) = c; T(1, 2) = -s; T(2, 1) = s; T(2, 2) = c; return T; }
static M4 rot_z(double a) { M4 T = M4::Identity(); double c = std::cos(a), s = std::sin(a);
  T(0, 0) = c; T(0, 1) = -s; T(1, 0) = s; T(1, 1) = c; return T; }
static M4 tr(double x, double y, double z) { M4 T = M4::Identity(); T(0, 3) = x; T(1, 3) = y; T(2, 3) = z; return T; }
static M4 from_rows(const double* p) { M4 T; for (int i = 0; i < 4; ++i) for (int j = 0; j < 4; ++j) T(i, j) = p[4 * i + j]; return T; }
static SE3 se3(const M4& T) { return SE3(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>())); }

struct Arm {
  Model model;
  JointIndex last = 0;
  FrameIndex tool = 0;
  SE3 tool_in_last;
  Vec viscous, coulomb_pos, coulomb_neg;  // G^2 B, |G| Tc+, |G| Tc-
};

static Arm build(const Robot& R, double extra_armature = 0.0) {
  Arm arm;
  Model& m = arm.model;
  m.gravity.linear() = Eigen::Vector3d(R.gravity[0], R.gravity[1], R.gravity[2]);
  m.gravity.angular().setZero();
  M4 S = from_rows(R.base);
  JointIndex parent = 0;
  Vec armature(R.n);
  arm.viscous.resize(R.n); arm.coulomb_pos.resize(R.n); arm.coulomb_neg.resize(R.n);
  for (int i = 0; i < R.n; ++i) {
    const Link& L = R.links[i];
    const bool revolute = L.type == 'R';
    M4 at, next;
    if (R.modified) {
      const M4 pre = rot_x(L.alpha) * tr(L.a, 0, 0);
      at = revolute ? M4(pre * tr(0, 0, L.d) * rot_z(L.offset)) : M4(pre * rot_z(L.theta) * tr(0, 0, L.offset));
      next = M4::Identity();
    } else {
      const M4 post = tr(L.a, 0, 0) * rot_x(L.alpha);
      at = revolute ? rot_z(L.offset) : M4(rot_z(L.theta) * tr(0, 0, L.offset));
      next = revolute ? M4(tr(0, 0, L.d) * post) : post;
    }
    const std::string name = "joint" + std::to_string(i + 1);
    const JointIndex j = revolute ? m.addJoint(parent, JointModelRZ(), se3(S * at), name)
                                  : m.addJoint(parent, JointModelPZ(), se3(S * at), name);
    Eigen::Matrix3d I;
    for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) I(r, c) = L.I[3 * r + c];
    m.appendBodyToJoint(j, Inertia(L.m, Eigen::Vector3d(L.r[0], L.r[1], L.r[2]), Symmetric3(I)), se3(next));
    armature[i] = L.G * L.G * L.Jm + extra_armature;
    arm.viscous[i] = L.G * L.G * L.B;
    arm.coulomb_pos[i] = std::abs(L.G) * L.tc_pos;
    arm.coulomb_neg[i] = std::abs(L.G) * L.tc_neg;
    parent = j;
    S = next;
  }
  m.armature = armature;
  arm.last = parent;
  arm.tool_in_last = se3(S * from_rows(R.tool));
  arm.tool = m.addFrame(Frame("tool", arm.last, 0, arm.tool_in_last, OP_FRAME));
  return arm;
}

// tau += the torque that overcomes friction at rates qd (rtb: tau = rigid body - friction(qd)).
static inline void add_friction(const Arm& arm, const Vec& qd, Vec& tau) {
  for (Eigen::Index j = 0; j < qd.size(); ++j) {
    const double v = qd[j];
    tau[j] += arm.viscous[j] * v + (v > 0 ? arm.coulomb_pos[j] : v < 0 ? arm.coulomb_neg[j] : 0.0);
  }
}

static double rel_err(double x, double ref) { return std::abs(x - ref) / (1.0 + std::abs(ref)); }

struct Check { double fk = 0, jacob0 = 0, rne = 0, inertia = 0, aba = 0; bool aba_finite = true; };

static Check check(const Robot& R) {
  Check c;
  Arm arm = build(R);
  const Model& m = arm.model;
  Data d(m);
  const int n = R.n;
  Data::Matrix6x J(6, n);
  for (int k = 0; k < R.nfk; ++k) {
    const FkCase& C = R.fk[k];
    const Vec q = Eigen::Map<const Vec>(C.q, n);
    forwardKinematics(m, d, q);
    const M4 T = (d.oMi[arm.last] * arm.tool_in_last).toHomogeneousMatrix();
    for (int i = 0; i < 16; ++i) c.fk = std::max(c.fk, rel_err(T(i / 4, i % 4), C.T[i]));
    J.setZero();
    computeFrameJacobian(m, d, q, arm.tool, LOCAL_WORLD_ALIGNED, J);
    for (int r = 0; r < 6; ++r) for (int j = 0; j < n; ++j) c.jacob0 = std::max(c.jacob0, rel_err(J(r, j), C.J0[r * n + j]));
  }
  for (int k = 0; k < R.ndyn; ++k) {
    const DynCase& C = R.dyn[k];
    const Vec q = Eigen::Map<const Vec>(C.q, n), qd = Eigen::Map<const Vec>(C.qd, n), qdd = Eigen::Map<const Vec>(C.qdd, n);
    Vec tau = rnea(m, d, q, qd, qdd);
    add_friction(arm, qd, tau);
    for (int j = 0; j < n; ++j) c.rne = std::max(c.rne, rel_err(tau[j], C.tau[j]));
    crba(m, d, q);
    d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
    for (int r = 0; r < n; ++r) for (int j = 0; j < n; ++j) c.inertia = std::max(c.inertia, rel_err(d.M(r, j), C.M[r * n + j]));
    const Vec a = aba(m, d, q, qd, Eigen::Map<const Vec>(C.tau_nofriction, n));
    if (!a.allFinite()) c.aba_finite = false;
    else for (int j = 0; j < n; ++j) c.aba = std::max(c.aba, rel_err(a[j], qdd[j]));
  }
  return c;
}

// `linklab bench`'s time_op: (median, minimum) ns per call over BATCHES batches.
template <class F> static void time_op(const Robot& R, const char* op, F&& f, const char* note = nullptr) {
  typedef std::chrono::steady_clock clock;
  size_t calls = 1;
  for (;;) {
    const auto t = clock::now();
    for (size_t k = 0; k < calls; ++k) f(k);
    if (std::chrono::duration<double>(clock::now() - t).count() > 1e-3 || calls > (size_t(1) << 24)) break;
    calls *= 2;
  }
  std::vector<double> per_call(BATCHES);
  for (int b = 0; b < BATCHES; ++b) {
    const auto t = clock::now();
    for (size_t k = 0; k < calls; ++k) f(size_t(b) * calls + k);
    per_call[b] = std::chrono::duration<double, std::nano>(clock::now() - t).count() / double(calls);
  }
  std::sort(per_call.begin(), per_call.end());
  std::printf("{\"robot\":\"%s\",\"op\":\"%s\",\"ns_median\":%.1f,\"ns_min\":%.1f,\"calls_per_batch\":%zu%s%s%s}\n",
              R.key, op, per_call[BATCHES / 2], per_call[0], calls, note ? ",\"note\":\"" : "", note ? note : "", note ? "\"" : "");
  std::fflush(stdout);
}

static void bench(const Robot& R, bool aba_singular) {
  const int n = R.n;
  Arm arm = build(R);
  const Model& m = arm.model;
  Data d(m);
  // The same pool as linklab_kin::rng::benchmark_pool(model, 256).
  SplitMix64 rng(SEED);
  std::vector<Vec> Q(POOL, Vec(n)), QD(POOL, Vec(n)), TAU(POOL);
  for (auto& q : Q) for (int j = 0; j < n; ++j) q[j] = rng.uniform(R.links[j].qlo, R.links[j].qhi);
  for (auto& qd : QD) for (int j = 0; j < n; ++j) qd[j] = rng.uniform(-1.0, 1.0);
  // aba needs an invertible M: where the reference arm's is singular (the UR5's last link has
  // no inertia about its joint), aba is timed on the arm with 1e-6 more armature on every joint.
  Arm arm_aba = build(R, aba_singular ? 1e-6 : 0.0);
  const Model& ma = arm_aba.model;
  Data da(ma);
  double roundtrip = 0;
  for (int k = 0; k < POOL; ++k) {
    TAU[k] = rnea(ma, da, Q[k], QD[k], QD[(k + 1) % POOL]);
    const Vec a = aba(ma, da, Q[k], QD[k], TAU[k]);
    roundtrip = std::max(roundtrip, (a - QD[(k + 1) % POOL]).cwiseAbs().maxCoeff());
  }
  std::printf("{\"check\":\"%s\",\"pool_aba_of_rne_maxabs\":%.3e}\n", R.key, roundtrip);
  Data::Matrix6x J = Data::Matrix6x::Zero(6, n);
  const JointIndex last = arm.last;
  const SE3 tool_in_last = arm.tool_in_last;

  time_op(R, "fk", [&](size_t k) {
    const Vec& q = Q[k % POOL];
    escape(&q);
    forwardKinematics(m, d, q);
    SE3 T = d.oMi[last] * tool_in_last;
    escape(&T);
  });
  time_op(R, "fk_jacobian", [&](size_t k) {
    const Vec& q = Q[k % POOL];
    escape(&q);
    computeFrameJacobian(m, d, q, arm.tool, LOCAL_WORLD_ALIGNED, J);
    escape(J.data());
  });
  time_op(R, "rne", [&](size_t k) {
    const Vec& q = Q[k % POOL];
    escape(&q);
    rnea(m, d, q, QD[k % POOL], QD[(k + 1) % POOL]);
    add_friction(arm, QD[k % POOL], d.tau);
    escape(d.tau.data());
  });
  time_op(R, "inertia", [&](size_t k) {
    const Vec& q = Q[k % POOL];
    escape(&q);
    crba(m, d, q);
    d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
    escape(d.M.data());
  });
  time_op(R, "aba", [&](size_t k) {
    const Vec& q = Q[k % POOL];
    escape(&q);
    aba(ma, da, q, QD[k % POOL], TAU[k % POOL]);
    escape(da.ddq.data());
  }, aba_singular ? "M(q) is singular for this arm: aba timed with 1e-6 more armature on every joint" : nullptr);
}

int main(int argc, char** argv) {
  std::string only;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--robot" && i + 1 < argc) only = argv[++i];
    else if (a == "--force") force = true;
    else {
      std::fprintf(stderr, "usage: %s [--robot KEY] [--force]\n", argv[0]);
      return 2;
    }
  }
  std::printf("{\"meta\":{\"pinocchio\":\"%s\",\"eigen\":\"%d.%d.%d\",\"compiler\":\"%s\",\"pool\":%d,\"batches\":%d,\"seed\":%llu}}\n",
              PINOCCHIO_VERSION, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, __VERSION__, POOL, BATCHES,
              (unsigned long long)SEED);
  const double tol = 1e-9;  // relative: |x - ref| / (1 + |ref|)
  bool all_ok = true, any = false;
  std::vector<bool> singular(NROBOTS, false);
  for (int i = 0; i < NROBOTS; ++i) {
    const Robot& R = ROBOTS[i];
    if (!only.empty() && only != R.key) continue;
    any = true;
    const Check c = check(R);
    singular[i] = !c.aba_finite;
    const bool ok = c.fk <= tol && c.jacob0 <= tol && c.rne <= tol && c.inertia <= tol && (!c.aba_finite || c.aba <= 1e-7);
    all_ok = all_ok && ok;
    char aba[48];
    if (c.aba_finite) std::snprintf(aba, sizeof aba, "%.3e", c.aba);
    else std::snprintf(aba, sizeof aba, "\"M singular\"");
    std::printf("{\"check\":\"%s\",\"reference\":\"%s\",\"cases\":%d,\"fk\":%.3e,\"jacob0\":%.3e,\"rne\":%.3e,\"inertia\":%.3e,\"aba\":%s,\"ok\":%s}\n",
                R.key, R.name, std::min(R.nfk, R.ndyn), c.fk, c.jacob0, c.rne, c.inertia, aba, ok ? "true" : "false");
  }
  std::fflush(stdout);
  if (!any) { std::fprintf(stderr, "pin_bench: no robot %s\n", only.c_str()); return 2; }
  if (!all_ok && !force) {
    std::fprintf(stderr, "pin_bench: Pinocchio's results differ from the reference data (relative tolerance %g); --force times anyway\n", tol);
    return 1;
  }
  for (int i = 0; i < NROBOTS; ++i)
    if (only.empty() || only == ROBOTS[i].key) bench(ROBOTS[i], singular[i]);
  return 0;
}
