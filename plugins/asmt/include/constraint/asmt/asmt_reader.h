#ifndef CONSTRAINT_ASMT_ASMT_READER_H_
#define CONSTRAINT_ASMT_ASMT_READER_H_

#include <string>
#include <vector>

#include "constraint/io/reader.h"
#include "constraint/io/reader_registry.h"

namespace constraint {

/// The FreeCAD Assembly / OndselSolver format (".asmt") as a Reader: ReadAsmtFile, with
/// ReadOptions::skip_unsupported_joints and apply_motions as the AsmtReadOptions of the
/// same names, then ToProblem. Takes no joints file. Stateless; copyable.
class AsmtReader final : public Reader {
 public:
  std::string name() const override { return "FreeCAD assembly"; }
  std::vector<std::string> extensions() const override { return {".asmt"}; }

 private:
  StatusOr<Problem> DoRead(const std::string& path, const ReadOptions& options) const override;
};

/// Registers AsmtReader for ".asmt".
void RegisterAsmtReader(ReaderRegistry* registry);

}  // namespace constraint

#endif  // CONSTRAINT_ASMT_ASMT_READER_H_
