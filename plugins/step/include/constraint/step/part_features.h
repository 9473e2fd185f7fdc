#ifndef CONSTRAINT_STEP_PART_FEATURES_H_
#define CONSTRAINT_STEP_PART_FEATURES_H_

#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <TopoDS_Shape.hxx>

#include "constraint/model/frame.h"

namespace constraint::step {

/// The surface type of a face, as far as joints care.
enum class FaceKind { kPlane, kCylinder, kCone, kSphere, kTorus, kOther };

std::string_view FaceKindName(FaceKind kind);  ///< "plane", "cylinder", …

/// The geometry of one face of a part, in the part's coordinates.
///
/// Faces are numbered from 1 in the order of TopExp::MapShapes(shape, TopAbs_FACE), the
/// numbering OpenCASCADE and FreeCAD ("Face3") use.
struct FaceFeature {
  int index = 0;
  FaceKind kind = FaceKind::kOther;
  /// Plane: the point at the middle of the face's parameter range. Cylinder, cone: the
  /// point of the axis at the middle of the face's axial range. Sphere: the centre.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Plane: the outward unit normal (the face's orientation applied). Cylinder, cone:
  /// the unit axis direction (its sign is the surface's, not meaningful). Sphere: the
  /// surface's z axis.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  /// A unit direction perpendicular to `direction` (the surface's x axis).
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  double radius = 0.0;     ///< Cylinder and sphere; 0 otherwise.
  double length = 0.0;     ///< Cylinder, cone: the axial length of the face's range.
  /// Axis-aligned bounds of the face in part coordinates (OpenCASCADE's, slightly
  /// enlarged by the face tolerance).
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();

  /// The frame a joint uses on this feature: origin `point`, z `direction`, x `x`.
  Frame ToFrame() const;
};

/// Every face of `shape`, numbered as above. An empty shape has none.
std::vector<FaceFeature> FaceFeatures(const TopoDS_Shape& shape);

/// The same feature seen through the rigid transform `t` (part → world).
FaceFeature Transformed(const FaceFeature& feature, const Eigen::Matrix4d& t);

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_PART_FEATURES_H_
