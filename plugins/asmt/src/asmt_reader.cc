#include "constraint/asmt/asmt_reader.h"

#include <memory>

#include "constraint/asmt/asmt_file.h"

namespace constraint {

StatusOr<Problem> AsmtReader::DoRead(const std::string& path, const ReadOptions& options) const {
  AsmtReadOptions asmt;
  asmt.skip_unsupported_joints = options.skip_unsupported_joints;
  asmt.apply_motions = options.apply_motions;
  StatusOr<AsmtFile> file = ReadAsmtFile(path, asmt);
  if (!file.ok()) return file.status();
  return ToProblem(*file);
}

void RegisterAsmtReader(ReaderRegistry* registry) { registry->Register(std::make_unique<AsmtReader>()); }

}  // namespace constraint
