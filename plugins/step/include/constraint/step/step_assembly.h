#ifndef CONSTRAINT_STEP_STEP_ASSEMBLY_H_
#define CONSTRAINT_STEP_STEP_ASSEMBLY_H_

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <TopoDS_Shape.hxx>

#include "constraint/status.h"

namespace constraint::step {

/// An sRGB colour, each channel in [0, 1].
using Rgb = std::array<double, 3>;

/// One node of a STEP assembly's occurrence tree: a root, an assembly occurrence or a
/// part occurrence. A sub-assembly used twice appears twice (the tree is expanded).
struct StepNode {
  std::string name;      ///< The occurrence's name, else its product's name.
  std::string product;   ///< Name of the product (the referred assembly or part).
  bool is_assembly = false;
  int parent = -1;       ///< Index in StepAssembly::tree; -1 for a root.
  std::vector<int> children;
  Eigen::Matrix4d location = Eigen::Matrix4d::Identity();  ///< Relative to the parent.
  std::optional<Rgb> color;  ///< Of the occurrence, else of its product.
  int part = -1;         ///< Index in StepAssembly::parts for a part occurrence.
};

/// A part occurrence: a leaf of the tree, one rigid body to the solver.
struct StepPart {
  std::string name;      ///< The occurrence's name, else its product's name.
  std::string product;   ///< The part's product name.
  /// The names from the root down to this occurrence, joined by '/'; unique within
  /// the file (occurrences of the same name under one parent get "#2", "#3"…).
  std::string path;
  int node = -1;         ///< Index in StepAssembly::tree.
  /// World placement of the part's coordinates: the product of the locations along
  /// the path (a rigid transform).
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();
  std::optional<Rgb> color;
  TopoDS_Shape shape;    ///< In the part's own coordinates (placement not applied).
};

class StepDocument;  // The OCAF document behind a StepAssembly (opaque).

/// A STEP assembly as read through OpenCASCADE's XCAF: the occurrence tree, the parts
/// with their world placements and shapes, and the document they came from, which
/// WriteStepAssembly writes back with new placements.
///
/// Copyable; copies share the document (read-only between writes).
struct StepAssembly {
  std::string source;    ///< The file read (or the name given to CreateStepAssembly).
  std::vector<StepNode> tree;
  std::vector<StepPart> parts;
  std::shared_ptr<StepDocument> document;

  /// The part named `name_or_path`: an exact path first, else the one part whose name
  /// (or, failing that, product name) it is. An error lists the candidates when the
  /// name is ambiguous (StatusCode::kInvalidArgument) and some part names when nothing
  /// matches (kNotFound).
  StatusOr<int> FindPart(std::string_view name_or_path) const;
  /// The placements as read, one per part (the argument WriteStepAssembly takes).
  std::vector<Eigen::Matrix4d> Placements() const;
};

/// Reads a STEP file (AP203/AP214/AP242) with its assembly structure, names and
/// colours. Errors are one line naming the file: missing or unreadable, not STEP,
/// nothing transferred, no part in it. Never throws.
StatusOr<StepAssembly> ReadStepAssembly(const std::string& path);

/// A part for CreateStepAssembly.
struct NewPart {
  std::string name;
  TopoDS_Shape shape;    ///< In the part's own coordinates.
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();  ///< Rigid.
  std::optional<Rgb> color;
};

/// An in-memory one-level assembly `name` of the given parts (each its own product and
/// one occurrence), as ReadStepAssembly would return it after writing it to a file.
StatusOr<StepAssembly> CreateStepAssembly(const std::string& name, std::span<const NewPart> parts);

/// Writes `assembly` to `path` as STEP (AP214) with each part at `placements[i]` (world,
/// parallel to assembly.parts): names, colours and the tree are kept; only occurrence
/// locations change. A part's location is changed on the deepest occurrence along its
/// path that is used once (so a shared sub-assembly is moved as a whole); two parts that
/// would need that occurrence in different places are an error, as is moving a part
/// that is not an assembly component (a bare root shape). Placements equal to the
/// ones read (to 1e-12) leave their occurrence alone.
///
/// Not thread-safe for one document: do not write copies of one StepAssembly
/// concurrently. The document is restored before returning.
Status WriteStepAssembly(const StepAssembly& assembly, std::span<const Eigen::Matrix4d> placements,
                         const std::string& path);

/// How far `transform` is from a rigid transform: the largest entry of RᵀR − I, of the
/// last row − (0, 0, 0, 1), and |det R − 1|.
double RigidDefect(const Eigen::Matrix4d& transform);

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_STEP_ASSEMBLY_H_
