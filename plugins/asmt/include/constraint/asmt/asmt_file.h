#ifndef CONSTRAINT_ASMT_ASMT_FILE_H_
#define CONSTRAINT_ASMT_ASMT_FILE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "constraint/io/mechanism_file.h"
#include "constraint/model/assembly.h"
#include "constraint/status.h"

namespace constraint {

/// How ReadAsmtFile maps what has no exact counterpart in an Assembly.
struct AsmtReadOptions {
  /// Joints that are not lower pairs (gears, rack and pinion, screws, angle and
  /// parallel-axes constraints…) refuse the file by default, with every such joint named
  /// in the message. When true they are left out and each one is a warning.
  bool skip_unsupported_joints = false;
  /// A RotationalMotion or TranslationalMotion drives its joint at the value its
  /// expression takes at the start time (SimulationParameters tstart), the state the
  /// file's placement shows. When false, motions are not applied (one warning each) and
  /// the driven joints move freely.
  bool apply_motions = true;
  /// Sliding variables (prismatic, cylindrical and planar lengths) without limits are
  /// bounded by ±length_range_factor × the assembly's size: the diagonal of the box
  /// holding every marker in the file's placement (and every distance or offset the
  /// joints give), 1 if that is 0. Must be > 0.
  double length_range_factor = 10.0;
};

/// An OndselSolver (FreeCAD Assembly) `.asmt` file as an Assembly.
///
/// Bodies: the assembly itself (named as in the file, fixed: its markers are on the
/// ground), then every part in file order, then one virtual body per compound joint
/// ("<joint>/link"). Joints relate marker I (body_a) to marker J (body_b).
struct AsmtFile {
  std::string path;
  std::string name;  ///< The file's assembly name ("Assembly1").
  Assembly assembly;
  /// The file's placement: one pose per body of `assembly` (same order), in the
  /// assembly's frame (the ground at identity). Virtual bodies are placed where the
  /// file's marker positions put them.
  std::vector<Eigen::Matrix4d> placements;
  /// Bound used for sliding variables without limits (see AsmtReadOptions).
  double length_bound = 0.0;
  /// What was mapped approximately or left out (skipped joints, motions not applied,
  /// rotation matrices projected, ignored fields), one line each naming the item.
  std::vector<std::string> warnings;
};

/// Reads an `.asmt` file (the format OndselSolver writes: an indentation-structured
/// text, "Assembly" then Name, Position3D, RotationMatrix, RefPoints with Markers,
/// Parts, ConstraintSets with Joints, Motions and Limits, …; the TimeSeries that may
/// follow is ignored).
///
/// Joint mapping (OndselSolver's constraint definitions; frames coincide at q = 0):
/// FixedJoint → fixed, RevoluteJoint → revolute, CylindricalJoint → cylindrical,
/// TranslationalJoint → prismatic, SphericalJoint → spherical, UniversalJoint →
/// universal (OndselSolver's cross axes are z of I and z of J, so frame J is reordered
/// to put z_J on the universal's second axis), PlanarJoint → planar at marker I shifted
/// by its offset along z. Compound joints get a virtual body: RevRevJoint = revolute ·
/// link of length distanceIJ · parallel revolute; RevCylJoint = cylindrical · link ·
/// parallel revolute; CylSphJoint = cylindrical · link · spherical; SphSphJoint =
/// universal · link · spherical; PointInLineJoint = prismatic · spherical;
/// PointInPlaneJoint = two prismatics · spherical. OndselSolver accepts z_J = −z_I for
/// the axis joints and four relative orientations for fixed and translational joints;
/// each joint is modelled on the branch the file's placement is nearest.
///
/// Limits (RotationLimit, TranslationLimit on a joint) become ranges; a one-sided
/// rotation limit is completed by ±π. Errors are one line naming the file, the item
/// and the field ("f.asmt: part 'Part2': RotationMatrix: not a rotation (…)"); an
/// unsupported joint is refused by name unless options.skip_unsupported_joints.
/// Never throws on bad input.
StatusOr<AsmtFile> ReadAsmtFile(const std::string& path, const AsmtReadOptions& options = {});

/// The same from the file's text; `path` only names the source in messages.
StatusOr<AsmtFile> ParseAsmt(const std::string& text, const std::string& path,
                             const AsmtReadOptions& options = {});

/// A Problem holding the assembly (default solver settings, the warnings), for
/// SolveMechanism and the command line.
Problem ToProblem(const AsmtFile& file);

}  // namespace constraint

#endif  // CONSTRAINT_ASMT_ASMT_FILE_H_
