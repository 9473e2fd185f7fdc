#ifndef CONSTRAINT_STEP_JOINT_INFERENCE_H_
#define CONSTRAINT_STEP_JOINT_INFERENCE_H_

#include <string>
#include <string_view>
#include <vector>

#include "constraint/model/frame.h"
#include "constraint/model/joint.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"

namespace constraint::step {

/// The geometric coincidence a candidate joint comes from.
enum class FeatureMatch {
  kCoaxialCylinders,   ///< Same axis line: a pin in a hole → revolute (or cylindrical).
  kCoincidentPlanes,   ///< Same plane, opposite normals: faces in contact → planar.
  kConcentricSpheres,  ///< Same centre: a ball in a socket → spherical.
};

std::string_view FeatureMatchName(FeatureMatch match);  ///< "coaxial cylinders", …

struct InferenceOptions {
  /// Distances (model units): between axis lines, planes or centres, and the gap
  /// allowed between the faces' bounding boxes.
  double linear_tolerance = 1e-6;
  /// Angles (radians) between axes or normals.
  double angular_tolerance = 1e-6;
  bool cylinders = true;
  bool planes = true;
  bool spheres = true;
};

/// A joint the geometry suggests between two parts, at their placement in the file.
struct JointCandidate {
  FeatureMatch match = FeatureMatch::kCoaxialCylinders;
  JointType type = JointType::kRevolute;  ///< revolute, planar or spherical.
  int part_a = -1, part_b = -1;           ///< Indices in StepAssembly::parts, a < b.
  int face_a = 0, face_b = 0;             ///< Face numbers (from 1, see FaceFeatures).
  double radius_a = 0.0, radius_b = 0.0;  ///< Cylinders and spheres.
  /// The joint's frames in each part's coordinates. They coincide in the file's
  /// placement (q = 0 there): on the common axis (z along it, the origin at the middle
  /// of the two faces' axial ranges), on the common plane (z the outward normal of
  /// face_a) or at the common centre.
  Frame frame_a, frame_b;

  /// The candidate as a joint named `name` (explicit frames, no limits).
  StepJoint ToJoint(std::string name) const;
};

/// Proposes joints from coincident features of every two parts, whose faces' bounding
/// boxes must also touch (within the linear tolerance). Coaxial cylinders need equal
/// radii or one inside the other along a common stretch of axis. One candidate per two
/// parts and common axis line, plane or centre (the lowest face numbers), ordered by
/// parts, then faces.
std::vector<JointCandidate> InferJoints(const StepAssembly& step, const InferenceOptions& options = {});

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_JOINT_INFERENCE_H_
