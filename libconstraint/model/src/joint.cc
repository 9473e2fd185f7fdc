#include "constraint/model/joint.h"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "constraint/model/rigid_transform.h"

namespace constraint {
namespace {

using enum VariableKind;
constexpr JointVariableSpec kRevolute[] = {{"theta", kAngle, Axis::kZ}};
constexpr JointVariableSpec kPrismatic[] = {{"d", kLength, Axis::kZ}};
constexpr JointVariableSpec kCylindrical[] = {{"theta", kAngle, Axis::kZ},
                                              {"d", kLength, Axis::kZ}};
constexpr JointVariableSpec kUniversal[] = {{"theta1", kAngle, Axis::kZ},
                                            {"theta2", kAngle, Axis::kY}};
constexpr JointVariableSpec kSpherical[] = {
    {"theta1", kAngle, Axis::kZ}, {"theta2", kAngle, Axis::kY}, {"theta3", kAngle, Axis::kX}};
constexpr JointVariableSpec kPlanar[] = {
    {"theta", kAngle, Axis::kZ}, {"x", kLength, Axis::kX}, {"y", kLength, Axis::kY}};

struct TypeName {
  JointType type;
  std::string_view name;
};
constexpr std::array<TypeName, 7> kTypeNames = {{{JointType::kRevolute, "revolute"},
                                                 {JointType::kPrismatic, "prismatic"},
                                                 {JointType::kCylindrical, "cylindrical"},
                                                 {JointType::kSpherical, "spherical"},
                                                 {JointType::kUniversal, "universal"},
                                                 {JointType::kPlanar, "planar"},
                                                 {JointType::kFixed, "fixed"}}};

Eigen::Vector3d AxisVector(Axis axis) {
  switch (axis) {
    case Axis::kX: return Eigen::Vector3d::UnitX();
    case Axis::kY: return Eigen::Vector3d::UnitY();
    case Axis::kZ: break;
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

std::span<const JointVariableSpec> JointVariables(JointType type) {
  switch (type) {
    case JointType::kRevolute: return kRevolute;
    case JointType::kPrismatic: return kPrismatic;
    case JointType::kCylindrical: return kCylindrical;
    case JointType::kSpherical: return kSpherical;
    case JointType::kUniversal: return kUniversal;
    case JointType::kPlanar: return kPlanar;
    case JointType::kFixed: break;
  }
  return {};
}

Range DefaultJointRange(JointType type, size_t index) {
  if (type == JointType::kSpherical && index == 1) {
    return {-std::numbers::pi / 2, std::numbers::pi / 2};
  }
  return {-std::numbers::pi, std::numbers::pi};
}

std::string_view JointTypeName(JointType type) {
  for (const TypeName& t : kTypeNames) {
    if (t.type == type) return t.name;
  }
  return "unknown";
}

std::optional<JointType> ParseJointType(std::string_view name) {
  for (const TypeName& t : kTypeNames) {
    if (t.name == name) return t.type;
  }
  return std::nullopt;
}

Eigen::Matrix4d JointMotionMatrix(JointType type, std::span<const double> q) {
  const std::span<const JointVariableSpec> specs = JointVariables(type);
  if (q.size() != specs.size()) {
    throw std::invalid_argument("JointMotionMatrix: expected " + std::to_string(specs.size()) +
                                " values for a " + std::string(JointTypeName(type)) + " joint");
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < specs.size(); ++i) {
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
    if (specs[i].kind == VariableKind::kAngle) {
      step.block<3, 3>(0, 0) = Eigen::AngleAxisd(q[i], AxisVector(specs[i].axis)).toRotationMatrix();
    } else {
      step.block<3, 1>(0, 3) = q[i] * AxisVector(specs[i].axis);
    }
    m = m * step;
  }
  return m;
}

Eigen::Matrix4d JointTransform(const Joint& joint, std::span<const double> q) {
  return joint.frame_a.Transform() * JointMotionMatrix(joint.type, q) *
         RigidInverse(joint.frame_b.Transform());
}

}  // namespace constraint
