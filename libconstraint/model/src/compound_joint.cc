// The compound joints as chains of lower pairs (compound_joint.h; README, "Assembly
// form"). Each chain has exactly as many variables as the joint leaves freedoms (less
// the couplings it carries), so no variable of the search is redundant; constant twists
// are exact where they are quarter or half turns.
#include "constraint/model/compound_joint.h"

#include <cmath>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "constraint/model/rigid_transform.h"

namespace constraint {
namespace {

using Mat4 = Eigen::Matrix4d;
constexpr double kPi = std::numbers::pi;

struct NameOf {
  CompoundJointType type;
  std::string_view name;
};
constexpr NameOf kNames[] = {
    {CompoundJointType::kRevRev, "rev_rev"},
    {CompoundJointType::kRevCyl, "rev_cyl"},
    {CompoundJointType::kCylSph, "cyl_sph"},
    {CompoundJointType::kSphSph, "sph_sph"},
    {CompoundJointType::kPointInLine, "point_on_line"},
    {CompoundJointType::kPointInPlane, "point_in_plane"},
    {CompoundJointType::kLineInPlane, "line_in_plane"},
    {CompoundJointType::kPlanarOffset, "planar_offset"},
    {CompoundJointType::kParallelAxes, "parallel"},
    {CompoundJointType::kPerpendicular, "perpendicular"},
    {CompoundJointType::kAngle, "angle"},
    {CompoundJointType::kNoRotation, "no_rotation"},
    {CompoundJointType::kConstantVelocity, "constant_velocity"},
};

Mat4 RotZ(double a) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a), m(0, 1) = -std::sin(a);
  m(1, 0) = std::sin(a), m(1, 1) = std::cos(a);
  return m;
}
// Rx(a), exact for a quarter turn (cos π/2 would be 6e-17).
Mat4 RotX(double a) {
  Mat4 m = Mat4::Identity();
  const bool quarter = a == kPi / 2;
  const double c = quarter ? 0.0 : std::cos(a), s = quarter ? 1.0 : std::sin(a);
  m(1, 1) = c, m(1, 2) = -s;
  m(2, 1) = s, m(2, 2) = c;
  return m;
}
Mat4 RotY(double a) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a), m(0, 2) = std::sin(a);
  m(2, 0) = -std::sin(a), m(2, 2) = std::cos(a);
  return m;
}
Mat4 Trans(double x, double y, double z) {
  Mat4 m = Mat4::Identity();
  m(0, 3) = x, m(1, 3) = y, m(2, 3) = z;
  return m;
}
// Exact half turns about x (0), y (1), z (2).
Mat4 HalfTurn(int axis) {
  Mat4 t = Mat4::Identity();
  for (int k = 0; k < 3; ++k) {
    if (k != axis) t(k, k) = -1.0;
  }
  return t;
}
// Exact frames whose z is I's x (RotY(π/2)) and I's y (RotX(−π/2)).
Mat4 ZToX() {
  Mat4 m = Mat4::Zero();
  m(2, 0) = -1, m(1, 1) = 1, m(0, 2) = 1, m(3, 3) = 1;
  return m;
}
Mat4 ZToY() {
  Mat4 m = Mat4::Zero();
  m(0, 0) = 1, m(2, 1) = -1, m(1, 2) = 1, m(3, 3) = 1;
  return m;
}

class Chain {
 public:
  Chain(const CompoundJoint& joint, CompoundExpansion* out) : joint_(joint), out_(out) {}

  // A virtual body at a world pose; returns its name.
  std::string Link(const std::string& suffix, const Mat4& pose) {
    out_->bodies.push_back({joint_.name + "/" + suffix, false});
    out_->poses.push_back(pose);
    return out_->bodies.back().name;
  }
  size_t Add(const std::string& suffix, JointType type, const std::string& body_a, const Mat4& fa,
             const std::string& body_b, const Mat4& fb) {
    Joint j;
    j.name = suffix.empty() ? joint_.name : joint_.name + "/" + suffix;
    j.type = type;
    j.body_a = body_a;
    j.frame_a = Frame::FromTransform(fa);
    j.body_b = body_b;
    j.frame_b = Frame::FromTransform(fb);
    const auto specs = JointVariables(type);
    j.variables.resize(specs.size());
    for (size_t v = 0; v < specs.size(); ++v) {
      if (specs[v].kind == VariableKind::kLength) j.variables[v].range = joint_.length_range;
    }
    out_->freedoms += static_cast<int>(specs.size());
    out_->joints.push_back(std::move(j));
    return out_->joints.size() - 1;
  }

 private:
  const CompoundJoint& joint_;
  CompoundExpansion* out_;
};

}  // namespace

std::string_view CompoundJointTypeName(CompoundJointType type) {
  for (const NameOf& n : kNames) {
    if (n.type == type) return n.name;
  }
  return "?";
}

std::optional<CompoundJointType> ParseCompoundJointType(std::string_view name) {
  for (const NameOf& n : kNames) {
    if (n.name == name) return n.type;
  }
  return std::nullopt;
}

std::vector<std::string_view> CompoundJointTypeNames() {
  std::vector<std::string_view> names;
  for (const NameOf& n : kNames) names.push_back(n.name);
  return names;
}

CompoundParameter CompoundJointParameter(CompoundJointType type) {
  switch (type) {
    case CompoundJointType::kRevRev:
    case CompoundJointType::kRevCyl:
    case CompoundJointType::kCylSph:
    case CompoundJointType::kSphSph: return CompoundParameter::kDistance;
    case CompoundJointType::kPointInPlane:
    case CompoundJointType::kLineInPlane:
    case CompoundJointType::kPlanarOffset: return CompoundParameter::kOffset;
    case CompoundJointType::kAngle: return CompoundParameter::kAngle;
    default: return CompoundParameter::kNone;
  }
}

StatusOr<CompoundExpansion> ExpandCompoundJoint(const CompoundJoint& joint, const Mat4& pose_a,
                                                const Mat4& pose_b) {
  const std::string where = fmt::format("joint '{}'", joint.name);
  for (const auto& [field, frame] :
       {std::pair{"frame_a", &joint.frame_a}, std::pair{"frame_b", &joint.frame_b}}) {
    if (auto defect = FrameDefect(*frame)) {
      return Status::Error(fmt::format("{}: {}.{}", where, field, *defect));
    }
  }
  const CompoundParameter parameter = CompoundJointParameter(joint.type);
  if (parameter == CompoundParameter::kDistance &&
      !(joint.distance >= 0 && std::isfinite(joint.distance))) {
    return Status::Error(
        fmt::format("{}: distance: must be a finite length ≥ 0, got {}", where, joint.distance));
  }
  if (parameter == CompoundParameter::kOffset && !std::isfinite(joint.offset)) {
    return Status::Error(fmt::format("{}: offset: must be finite, got {}", where, joint.offset));
  }
  if (parameter == CompoundParameter::kAngle && !(joint.angle >= 0 && joint.angle <= kPi)) {
    return Status::Error(fmt::format(
        "{}: angle: must be in [0, π] radians (the angle between the two z axes), got {}", where,
        joint.angle));
  }

  CompoundExpansion out;
  Chain chain(joint, &out);
  const std::string& a = joint.body_a;
  const std::string& b = joint.body_b;
  Mat4 fi = Normalized(joint.frame_a).Transform();
  Mat4 fj = Normalized(joint.frame_b).Transform();
  if (parameter == CompoundParameter::kOffset) fi = fi * Trans(0, 0, joint.offset);
  const Mat4 wi = pose_a * fi;
  // Frame J in frame I, at the placement.
  const Mat4 rel = RigidInverse(wi) * pose_b * fj;
  const Eigen::Vector3d p = rel.block<3, 1>(0, 3);
  const Mat4 id = Mat4::Identity();
  const double azimuth = std::hypot(p.x(), p.y()) > 0 ? std::atan2(p.y(), p.x()) : 0.0;
  // The axis joints hold z_J = ±z_I: take the branch of the placement.
  auto flip_axis = [&] {
    if (rel(2, 2) < 0) fj = fj * HalfTurn(0);
  };
  // z_J = Rz(α)·Rx(φ)·e_z: the turn α about z_I that puts z_J where the placement has it.
  auto twist_azimuth = [&] {
    const double zx = rel(0, 2), zy = rel(1, 2);
    return std::hypot(zx, zy) > 0 ? std::atan2(zx, -zy) : 0.0;
  };
  auto set_angle = [&](size_t j, size_t v) { out.angle_about_z = std::pair{j, v}; };
  auto set_slide = [&](size_t j, size_t v) { out.slide_along_z = std::pair{j, v}; };

  // z_J = ±z_I (sign: +1, −1, or 0 for the placement's): planar then a slide along z.
  auto parallel = [&](int sign) {
    if (sign == 0) flip_axis();
    if (sign < 0) fj = fj * HalfTurn(0);
    const Mat4 r = RigidInverse(wi) * pose_b * fj;
    const double theta = std::atan2(r(1, 0), r(0, 0));
    const Eigen::Vector3d q = RotZ(-theta).block<3, 3>(0, 0) * p;
    const std::string v = chain.Link("link", wi * RotZ(theta) * Trans(q.x(), q.y(), 0));
    set_angle(chain.Add("I", JointType::kPlanar, a, fi, v, id), 0);
    set_slide(chain.Add("J", JointType::kPrismatic, v, id, b, fj), 0);
  };
  // z_I · z_J = cos φ, 0 < φ < π: planar, a slide along z_I, the constant twist Rx(φ), a
  // turn about z_J.
  auto twisted = [&](double phi) {
    const double alpha = twist_azimuth();
    const Eigen::Vector3d q = RotZ(-alpha).block<3, 3>(0, 0) * p;
    const Mat4 v1_pose = wi * RotZ(alpha) * Trans(q.x(), q.y(), 0);
    const std::string v1 = chain.Link("link1", v1_pose);
    const std::string v2 = chain.Link("link2", v1_pose * Trans(0, 0, q.z()));
    // The planar's turn is the azimuth of z_J, not a turn of J about z_I: no angle handle.
    chain.Add("I", JointType::kPlanar, a, fi, v1, id);
    set_slide(chain.Add("z", JointType::kPrismatic, v1, id, v2, id), 0);
    chain.Add("J", JointType::kRevolute, v2, RotX(phi), b, fj);
  };

  CompoundJointType type = joint.type;
  if (joint.distance == 0.0) {  // the distance compounds degenerate to simpler joints
    if (type == CompoundJointType::kCylSph) type = CompoundJointType::kPointInLine;
  }
  switch (type) {
    case CompoundJointType::kRevRev:
    case CompoundJointType::kRevCyl: {
      // z_J ∥ z_I at distance d: a turn (and slide) about z_I, a link of length d along
      // x, a parallel revolute.
      flip_axis();
      const bool slides = type == CompoundJointType::kRevCyl;
      const JointType first_type = slides ? JointType::kCylindrical : JointType::kRevolute;
      if (joint.distance == 0.0) {
        const size_t j = chain.Add("", first_type, a, fi, b, fj);
        set_angle(j, 0);
        if (slides) set_slide(j, 1);
        break;
      }
      const std::string v = chain.Link("link", wi * RotZ(azimuth) * Trans(0, 0, slides ? p.z() : 0.0));
      const size_t first = chain.Add("I", first_type, a, fi, v, id);
      if (slides) set_slide(first, 1);
      chain.Add("J", JointType::kRevolute, v, Trans(joint.distance, 0, 0), b, fj);
      break;
    }
    case CompoundJointType::kCylSph: {
      // J's origin on a cylinder of radius d about z_I.
      const std::string v = chain.Link("link", wi * RotZ(azimuth) * Trans(0, 0, p.z()));
      set_slide(chain.Add("I", JointType::kCylindrical, a, fi, v, id), 1);
      chain.Add("J", JointType::kSpherical, v, Trans(joint.distance, 0, 0), b, fj);
      break;
    }
    case CompoundJointType::kSphSph: {
      if (joint.distance == 0.0) {
        chain.Add("", JointType::kSpherical, a, fi, b, fj);
        break;
      }
      // A universal pointing a link of length d anywhere, then a ball. The universal's
      // singular directions (±z of its frame) are put perpendicular to the placement's
      // I→J direction.
      const Eigen::Vector3d u = p.norm() > 0 ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d::UnitX();
      Eigen::Index least;
      u.cwiseAbs().minCoeff(&least);
      const Eigen::Vector3d z0 = u.cross(Eigen::Vector3d::Unit(least)).normalized();
      Mat4 r0 = Mat4::Identity();
      r0.block<3, 1>(0, 0) = u, r0.block<3, 1>(0, 1) = z0.cross(u), r0.block<3, 1>(0, 2) = z0;
      const std::string v = chain.Link("link", wi * r0);
      chain.Add("I", JointType::kUniversal, a, fi * r0, v, id);
      chain.Add("J", JointType::kSpherical, v, Trans(joint.distance, 0, 0), b, fj);
      break;
    }
    case CompoundJointType::kPointInLine: {
      // A slide along z_I, then a ball.
      const std::string v = chain.Link("link", wi * Trans(0, 0, p.z()));
      set_slide(chain.Add("I", JointType::kPrismatic, a, fi, v, id), 0);
      chain.Add("J", JointType::kSpherical, v, id, b, fj);
      break;
    }
    case CompoundJointType::kPointInPlane: {
      // Slides along x_I and y_I, then a ball.
      const Mat4 v1_pose = wi * Trans(p.x(), 0, 0);
      const std::string v1 = chain.Link("link1", v1_pose);
      const std::string v2 = chain.Link("link2", v1_pose * Trans(0, p.y(), 0));
      chain.Add("x", JointType::kPrismatic, a, fi * ZToX(), v1, ZToX());
      chain.Add("y", JointType::kPrismatic, v1, ZToY(), v2, ZToY());
      chain.Add("J", JointType::kSpherical, v2, id, b, fj);
      break;
    }
    case CompoundJointType::kLineInPlane: {
      // J's origin in I's plane, z_J ⊥ z_I: planar, the quarter twist Rx(π/2), a turn
      // about z_J.
      const double alpha = twist_azimuth();
      const Eigen::Vector3d q = RotZ(-alpha).block<3, 3>(0, 0) * p;
      const std::string v = chain.Link("link", wi * RotZ(alpha) * Trans(q.x(), q.y(), 0));
      chain.Add("I", JointType::kPlanar, a, fi, v, id);  // its turn: the azimuth of z_J
      chain.Add("J", JointType::kRevolute, v, RotX(kPi / 2), b, fj);
      break;
    }
    case CompoundJointType::kPlanarOffset:
      flip_axis();
      set_angle(chain.Add("", JointType::kPlanar, a, fi, b, fj), 0);
      break;
    case CompoundJointType::kParallelAxes: parallel(0); break;
    case CompoundJointType::kPerpendicular: twisted(kPi / 2); break;
    case CompoundJointType::kAngle:
      if (joint.angle == 0.0) {
        parallel(+1);
      } else if (joint.angle == kPi) {
        parallel(-1);
      } else {
        twisted(joint.angle);
      }
      break;
    case CompoundJointType::kNoRotation: {
      // R_J = R_I up to a half turn about one of I's axes (the nearest to the
      // placement), then slides along x_I, y_I and z_I.
      int best = -1;
      double best_trace = -1e300;
      for (int axis = -1; axis < 3; ++axis) {
        const Mat4 s = axis < 0 ? id : HalfTurn(axis);
        const double trace = (s.block<3, 3>(0, 0).transpose() * rel.block<3, 3>(0, 0)).trace();
        if (trace > best_trace) best_trace = trace, best = axis;
      }
      if (best >= 0) fj = fj * HalfTurn(best);
      const Mat4 v1_pose = wi * Trans(p.x(), 0, 0);
      const std::string v1 = chain.Link("link1", v1_pose);
      const std::string v2 = chain.Link("link2", v1_pose * Trans(0, p.y(), 0));
      chain.Add("x", JointType::kPrismatic, a, fi * ZToX(), v1, ZToX());
      chain.Add("y", JointType::kPrismatic, v1, ZToY(), v2, ZToY());
      set_slide(chain.Add("J", JointType::kPrismatic, v2, id, b, fj), 0);
      break;
    }
    case CompoundJointType::kConstantVelocity: {
      // x_I·y_J + y_I·x_J = 0 holds on two sheets, R_IᵀR_J = T·Rx(π) and T·Ry(π), T a
      // turn about an axis in I's xy plane (J is I reflected across the bisecting
      // plane); they meet only folded back (z_J = z_I). Take the placement's sheet, and
      // write T = Rx(u)·Ry(w)·Rx(u): a double Cardan joint with no middle shaft, three
      // turns through one point and the coupling u₃ = u₁, regular at every bend short
      // of folded, straight (T = I) too, where a z-x-z chain would lose its azimuth
      // (README, "Assembly form", the constant-velocity joint). T is on the sheet
      // exactly when its unit quaternion has no z part: take the flip that leaves least.
      const Eigen::Matrix3d r = rel.block<3, 3>(0, 0);
      auto turn_of = [&](int flip) {
        return Eigen::Quaterniond(Eigen::Matrix3d(r * HalfTurn(flip).block<3, 3>(0, 0))).normalized();
      };
      const int flip = std::abs(turn_of(1).z()) < std::abs(turn_of(0).z()) ? 1 : 0;
      fj = fj * HalfTurn(flip);
      // Rx(u)·Ry(w)·Rx(u) is the quaternion (cos(w/2) cos u, cos(w/2) sin u, sin(w/2), 0);
      // with its w part ≥ 0, u is in [−π/2, π/2] and w in [−π, π].
      Eigen::Quaterniond q = turn_of(flip);
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      const double u = std::atan2(q.x(), q.w());
      const double w = 2 * std::atan2(q.y(), std::hypot(q.w(), q.x()));
      const Mat4 v1_pose = wi * RotX(u);
      const std::string v1 = chain.Link("link1", v1_pose);
      const std::string v2 = chain.Link("link2", v1_pose * RotY(w));
      const size_t first = chain.Add("I", JointType::kRevolute, a, fi * ZToX(), v1, ZToX());
      chain.Add("y", JointType::kRevolute, v1, ZToY(), v2, ZToY());
      const size_t last = chain.Add("J", JointType::kRevolute, v2, ZToX(), b, fj * ZToX());
      // (u, w) and (u + π, −w) are one turn: the outer turns keep to a half turn, whose
      // ends are the folded positions only.
      for (const size_t k : {first, last}) out.joints[k].variables[0].range = Range{-kPi / 2, kPi / 2};
      Coupling equal;
      equal.name = joint.name + "/coupling";
      equal.kind = CouplingKind::kBelt;  // an angle to an angle turning the same way
      equal.joint_a = out.joints[first].name;
      equal.joint_b = out.joints[last].name;
      equal.ratio = 1.0;
      equal.offset = 0.0;
      out.couplings.push_back(std::move(equal));
      out.freedoms -= 1;
      break;
    }
  }
  return out;
}

}  // namespace constraint
