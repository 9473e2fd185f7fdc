// ReadAsmtFile and ParseAsmt: an .asmt file's syntax (asmt_parse.cc), then what it means
// (asmt_mapping.cc), with errors named by the file.
#include "constraint/asmt/asmt_file.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "asmt_mapping.h"
#include "asmt_syntax.h"

namespace constraint {

StatusOr<AsmtFile> ParseAsmt(const std::string& text, const std::string& path,
                             const AsmtReadOptions& options) {
  try {
    return asmt_internal::MapAsmt(asmt_internal::ParseAsmtSyntax(text), path, options);
  } catch (const asmt_internal::AsmtError& e) {
    return Status::Error(path + ": " + e.what());
  } catch (const std::exception& e) {
    return Status::Error(path + ": cannot read: " + e.what());
  }
}

StatusOr<AsmtFile> ReadAsmtFile(const std::string& path, const AsmtReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": cannot read the file");
  return ParseAsmt(text.str(), path, options);
}

Problem ToProblem(const AsmtFile& file) {
  Problem m;
  m.path = file.path;
  m.name = file.name;
  m.assembly = file.assembly;
  m.placement = file.placements;  // the modes nearest the file's placement come first
  m.warnings = file.warnings;
  return m;
}

}  // namespace constraint
