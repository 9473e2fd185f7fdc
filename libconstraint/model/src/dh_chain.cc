#include "constraint/model/dh_chain.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace constraint {

std::vector<std::string> DhChain::VariableNames() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < links.size(); ++i) {
    // (fmt rather than "theta" + to_string: GCC 12 warns falsely on the latter, -Wrestrict)
    if (links[i].theta_varies()) names.push_back(fmt::format("theta{}", i + 1));
    if (links[i].d_varies()) names.push_back(fmt::format("d{}", i + 1));
  }
  return names;
}

Eigen::Matrix4d DhChain::TargetOrIdentity() const {
  return target ? *target : Eigen::Matrix4d::Identity();
}

Eigen::Matrix4d DhMatrix(double theta, double d, double alpha, double a) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0, sa, ca, d,                    //
      0, 0, 0, 1;
  return m;
}

Eigen::Matrix4d ForwardKinematics(const DhChain& chain, std::span<const double> values) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  size_t next = 0;
  auto take = [&]() {
    if (next >= values.size()) {
      throw std::invalid_argument("ForwardKinematics: fewer values than chain variables");
    }
    return values[next++];
  };
  for (const DhLink& link : chain.links) {
    const double theta = link.theta_varies() ? take() : link.theta;
    const double d = link.d_varies() ? take() : link.d;
    m = m * DhMatrix(theta, d, link.alpha, link.a);
  }
  if (next != values.size()) {
    throw std::invalid_argument("ForwardKinematics: more values than chain variables");
  }
  return m;
}

double ClosureResidual(const DhChain& chain, std::span<const double> values) {
  return (ForwardKinematics(chain, values) - chain.TargetOrIdentity()).cwiseAbs().maxCoeff();
}

}  // namespace constraint
