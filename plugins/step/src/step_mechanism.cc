// From STEP parts and joints on them to a constraint::Assembly, and back to placements.
#include "constraint/step/step_mechanism.h"

#include <algorithm>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "constraint/step/part_features.h"
#include "occt_convert.h"

namespace constraint::step {

using internal::RigidInverse;

namespace {

// A frame as a world-space triple, easier to fit than a 4×4.
struct WorldFrame {
  Eigen::Vector3d origin, x, z;
};

WorldFrame ToWorld(const Frame& f, const Eigen::Matrix4d& placement) {
  const Eigen::Matrix3d r = placement.topLeftCorner<3, 3>();
  return {r * f.origin + placement.topRightCorner<3, 1>(), (r * f.x).normalized(),
          (r * f.z).normalized()};
}

Frame ToPart(const WorldFrame& w, const Eigen::Matrix4d& placement) {
  const Eigen::Matrix4d inv = RigidInverse(placement);
  const Eigen::Matrix3d r = inv.topLeftCorner<3, 3>();
  Frame f;
  f.origin = r * w.origin + inv.topRightCorner<3, 1>();
  f.z = (r * w.z).normalized();
  f.x = r * w.x;
  f.x = (f.x - f.x.dot(f.z) * f.z).normalized();
  return f;
}

// `x` made perpendicular to unit `z`; a fallback axis when x is (nearly) along z.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& x, const Eigen::Vector3d& z,
                              const Eigen::Vector3d& fallback) {
  Eigen::Vector3d p = x - x.dot(z) * z;
  if (p.norm() > 1e-6) return p.normalized();
  p = fallback - fallback.dot(z) * z;
  if (p.norm() > 1e-6) return p.normalized();
  Eigen::Index i;
  z.cwiseAbs().minCoeff(&i);
  p = Eigen::Vector3d::Unit(i);
  return (p - p.dot(z) * z).normalized();
}

// Which face kinds a joint type can take its frame from, and the words for the error.
bool AcceptsFace(JointType type, FaceKind kind) {
  switch (type) {
    case JointType::kRevolute:
    case JointType::kCylindrical:
    case JointType::kPrismatic:
    case JointType::kUniversal: return kind == FaceKind::kCylinder;
    case JointType::kPlanar: return kind == FaceKind::kPlane;
    case JointType::kSpherical: return kind == FaceKind::kSphere;
    case JointType::kFixed:
      return kind == FaceKind::kCylinder || kind == FaceKind::kPlane || kind == FaceKind::kSphere;
  }
  return false;
}

std::string Needs(JointType type) {
  switch (type) {
    case JointType::kPlanar: return "a planar face";
    case JointType::kSpherical: return "a spherical face";
    case JointType::kFixed: return "a planar, cylindrical or spherical face";
    default: return "a cylindrical face";
  }
}

std::string Article(std::string_view word) {
  return (word.empty() || std::string_view("aeiou").find(word[0]) == std::string_view::npos)
             ? "a " : "an ";
}

// Fits a feature's frame to the reference frame within the freedom the feature leaves.
WorldFrame Fit(const FaceFeature& feature, const WorldFrame& reference) {
  WorldFrame w;
  switch (feature.kind) {
    case FaceKind::kCylinder:
    case FaceKind::kPlane: {
      w.z = feature.direction.dot(reference.z) < 0 ? -feature.direction : feature.direction;
      const Eigen::Vector3d d = reference.origin - feature.point;
      w.origin = feature.kind == FaceKind::kCylinder
                     ? Eigen::Vector3d(feature.point + d.dot(w.z) * w.z)   // onto the axis
                     : Eigen::Vector3d(reference.origin - d.dot(w.z) * w.z);  // onto the plane
      w.x = Perpendicular(reference.x, w.z, feature.x);
      break;
    }
    default:  // a sphere: its centre, the reference's orientation
      w.origin = feature.point;
      w.z = reference.z;
      w.x = reference.x;
      break;
  }
  return w;
}

}  // namespace

StatusOr<StepMechanism> MakeStepMechanism(const StepAssembly& step, std::span<const StepJoint> joints,
                                          std::span<const int> fixed_parts,
                                          std::span<const Coupling> couplings) {
  const int n_parts = static_cast<int>(step.parts.size());
  std::set<int> fixed;
  for (int p : fixed_parts) {
    if (p < 0 || p >= n_parts) {
      return Status::Error("fixed: part index " + std::to_string(p) + " out of range (" +
                           std::to_string(n_parts) + " parts)");
    }
    fixed.insert(p);
  }
  std::map<int, std::vector<FaceFeature>> features;  // per part, computed once
  auto feature_of = [&](int part, int face) -> const FaceFeature* {
    auto it = features.find(part);
    if (it == features.end()) it = features.emplace(part, FaceFeatures(step.parts[part].shape)).first;
    return face >= 1 && face <= static_cast<int>(it->second.size()) ? &it->second[face - 1] : nullptr;
  };

  std::vector<Joint> built;
  std::vector<std::pair<int, int>> joint_parts;  // parallel to built
  std::set<int> used(fixed.begin(), fixed.end());
  for (const StepJoint& sj : joints) {
    const std::string where = "joint '" + sj.name + "'";
    const JointEnd* ends[2] = {&sj.a, &sj.b};
    const FaceFeature* feature[2] = {nullptr, nullptr};
    for (int e = 0; e < 2; ++e) {
      const std::string side = e == 0 ? "a" : "b";
      const JointEnd& end = *ends[e];
      if (end.part < 0 || end.part >= n_parts) {
        return Status::Error(where + ": " + side + ".part: part index " + std::to_string(end.part) +
                             " out of range (" + std::to_string(n_parts) + " parts)");
      }
      const StepPart& part = step.parts[end.part];
      if (end.frame && end.face != 0) {
        return Status::Error(where + ": " + side + ": give a frame or a face, not both");
      }
      if (end.frame) {
        if (auto defect = FrameDefect(*end.frame)) {
          return Status::Error(where + ": " + side + ".frame." + *defect);
        }
      }
      if (end.face != 0) {
        feature[e] = feature_of(end.part, end.face);
        if (feature[e] == nullptr) {
          return Status::Error(where + ": " + side + ".face: part '" + part.path + "' has no face " +
                               std::to_string(end.face) + " (it has " +
                               std::to_string(features[end.part].size()) + ", numbered from 1)");
        }
        if (!sj.compound && !AcceptsFace(sj.type, feature[e]->kind)) {
          const std::string_view kind = FaceKindName(feature[e]->kind);
          return Status::Error(where + ": " + side + ".face: face " + std::to_string(end.face) +
                               " of part '" + part.path + "' is " + Article(kind) + std::string(kind) +
                               ", not what " + Article(JointTypeName(sj.type)) +
                               std::string(JointTypeName(sj.type)) + " joint needs (" +
                               Needs(sj.type) + ")");
        }
      }
    }
    if (sj.a.part == sj.b.part) {
      return Status::Error(where + ": a and b are the same part '" + step.parts[sj.a.part].path + "'");
    }
    const Eigen::Matrix4d& wa = step.parts[sj.a.part].placement;
    const Eigen::Matrix4d& wb = step.parts[sj.b.part].placement;
    // The natural frame of each side in the world, if it has one.
    std::optional<WorldFrame> w[2];
    for (int e = 0; e < 2; ++e) {
      const Eigen::Matrix4d& placement = e == 0 ? wa : wb;
      if (ends[e]->frame) w[e] = ToWorld(Normalized(*ends[e]->frame), placement);
      if (feature[e]) w[e] = ToWorld(feature[e]->ToFrame(), placement);
    }
    // Fit b to a unless only a is a feature (then a to b); a side without a frame takes
    // the other's.
    if (!w[0] && !w[1]) w[0] = ToWorld(Frame{}, wa);
    if (!w[0]) {
      w[0] = w[1];
    } else if (!w[1]) {
      w[1] = w[0];
    } else if (feature[1]) {
      w[1] = Fit(Transformed(*feature[1], wb), *w[0]);
    } else if (feature[0]) {
      w[0] = Fit(Transformed(*feature[0], wa), *w[1]);
    }
    Joint joint;
    joint.name = sj.name;
    joint.type = sj.type;
    joint.frame_a = ToPart(*w[0], wa);
    joint.frame_b = ToPart(*w[1], wb);
    joint.variables = sj.variables;
    joint_parts.emplace_back(sj.a.part, sj.b.part);
    used.insert(sj.a.part);
    used.insert(sj.b.part);
    built.push_back(std::move(joint));
  }

  StepMechanism mechanism;
  std::map<std::string, int> name_count;
  for (const StepPart& part : step.parts) ++name_count[part.name];
  std::map<int, std::string> body_name;
  AssemblyBuilder builder;
  std::map<int, Eigen::Matrix4d> body_pose;
  for (int p : used) {
    const StepPart& part = step.parts[p];
    body_name[p] = name_count[part.name] == 1 ? part.name : part.path;
    builder.AddBody({body_name[p], fixed.count(p) > 0});
    mechanism.body_parts.push_back(p);
    body_pose[p] = fixed.count(p) ? Eigen::Matrix4d::Identity() : part.placement;
    mechanism.poses.push_back(body_pose[p]);
  }
  // A fixed part's frames are expressed in the world: the ground is the world frame.
  auto on_body = [&](int part, const Frame& f) {
    if (!fixed.count(part)) return f;
    return Frame::FromTransform(step.parts[part].placement * Normalized(f).Transform());
  };
  for (size_t j = 0; j < built.size(); ++j) {
    Joint& joint = built[j];
    const auto [pa, pb] = joint_parts[j];
    joint.frame_a = on_body(pa, joint.frame_a);
    joint.frame_b = on_body(pb, joint.frame_b);
    joint.body_a = body_name[pa];
    joint.body_b = body_name[pb];
    if (const std::optional<CompoundJoint>& spec = joints[j].compound) {
      CompoundJoint c = *spec;
      c.name = joint.name;
      c.body_a = joint.body_a, c.frame_a = joint.frame_a;
      c.body_b = joint.body_b, c.frame_b = joint.frame_b;
      StatusOr<CompoundExpansion> e = ExpandCompoundJoint(c, body_pose[pa], body_pose[pb]);
      if (!e.ok()) return e.status();
      for (size_t v = 0; v < e->bodies.size(); ++v) {
        builder.AddBody(e->bodies[v]);
        mechanism.body_parts.push_back(-1);
        mechanism.poses.push_back(e->poses[v]);
      }
      for (const Joint& link : e->joints) builder.AddJoint(link);
      for (const Coupling& k : e->couplings) builder.AddCoupling(k);  // its chain's own relations
      continue;
    }
    builder.AddJoint(std::move(joint));
  }
  for (const Coupling& c : couplings) builder.AddCoupling(c);
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) return assembly.status();
  mechanism.assembly = std::move(*assembly);
  return mechanism;
}

std::vector<Eigen::Matrix4d> PartPlacements(const StepAssembly& step, const StepMechanism& mechanism,
                                            std::span<const Eigen::Matrix4d> poses,
                                            std::span<const std::string> pose_reference) {
  std::vector<Eigen::Matrix4d> placements = step.Placements();
  const auto& bodies = mechanism.assembly.bodies();
  for (size_t b = 0; b < bodies.size() && b < poses.size(); ++b) {
    if (bodies[b].fixed || mechanism.body_parts[b] < 0) continue;  // a virtual body has no part
    Eigen::Matrix4d placement = poses[b];
    if (b < pose_reference.size() && pose_reference[b] != bodies[b].name) {
      const std::optional<int> ref = mechanism.assembly.FindBody(pose_reference[b]);
      if (ref && !bodies[*ref].fixed && mechanism.body_parts[*ref] >= 0) {
        placement = step.parts[mechanism.body_parts[*ref]].placement * placement;
      }
    }
    placements[mechanism.body_parts[b]] = placement;
  }
  return placements;
}

}  // namespace constraint::step
