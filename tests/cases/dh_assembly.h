#ifndef CONSTRAINT_TESTS_CASES_DH_ASSEMBLY_H_
#define CONSTRAINT_TESTS_CASES_DH_ASSEMBLY_H_

#include <string>

#include <Eigen/Geometry>

#include "constraint/model/assembly.h"
#include "constraint/model/dh_chain.h"

namespace constraint::testing {

// A DH chain re-expressed as an assembly, built from the DH definition alone: body i
// carries frame i, so joint i acts about z of frame i−1 (frame_a = identity on body
// i−1) and frame_b places frame i: F_b⁻¹ = M(q)⁻¹ · Rz(θ) Tz(d) Rx(α) Tx(a), which is
// Tz(d) Rx(α) Tx(a) (R), Rz(θ) Rx(α) Tx(a) (P) or Rx(α) Tx(a) (C). A target closes the
// chain with a fixed joint from the last link to the ground placed at the target; a
// closed loop makes the ground the last link. Joint i is named "J<i>".
inline Assembly DhAsAssembly(const DhChain& chain) {
  auto rz = [](double t) { return Eigen::Affine3d(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ())); };
  auto rx = [](double t) { return Eigen::Affine3d(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX())); };
  auto tz = [](double d) { return Eigen::Affine3d(Eigen::Translation3d(0, 0, d)); };
  auto tx = [](double a) { return Eigen::Affine3d(Eigen::Translation3d(a, 0, 0)); };
  const size_t n = chain.links.size();
  const bool closed = !chain.target;
  AssemblyBuilder builder;
  builder.AddBody({"ground", true});
  auto body = [&](size_t i) { return i == 0 || (closed && i == n) ? std::string("ground") : "link" + std::to_string(i); };
  for (size_t i = 1; i <= n; ++i) {
    if (!(closed && i == n)) builder.AddBody({body(i), false});
  }
  for (size_t i = 0; i < n; ++i) {
    const DhLink& l = chain.links[i];
    Joint j;
    j.name = "J" + std::to_string(i + 1);
    j.body_a = body(i);
    j.body_b = body(i + 1);
    Eigen::Affine3d fb_inverse = rx(l.alpha) * tx(l.a);
    switch (l.joint) {
      case DhJoint::kRevolute:
        j.type = JointType::kRevolute;
        fb_inverse = tz(l.d) * fb_inverse;
        j.variables = {{l.theta_range, std::nullopt}};
        break;
      case DhJoint::kPrismatic:
        j.type = JointType::kPrismatic;
        fb_inverse = rz(l.theta) * fb_inverse;
        j.variables = {{l.d_range, std::nullopt}};
        break;
      case DhJoint::kCylindrical:
        j.type = JointType::kCylindrical;
        j.variables = {{l.theta_range, std::nullopt}, {l.d_range, std::nullopt}};
        break;
    }
    j.frame_b = Frame::FromTransform(fb_inverse.inverse().matrix());
    builder.AddJoint(std::move(j));
  }
  if (!closed) {
    Joint j;
    j.name = "target";
    j.type = JointType::kFixed;
    j.body_a = body(n);
    j.body_b = "ground";
    j.frame_b = Frame::FromTransform(*chain.target);
    builder.AddJoint(std::move(j));
  }
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) throw std::runtime_error(assembly.status().message());
  return std::move(assembly).value();
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_CASES_DH_ASSEMBLY_H_
