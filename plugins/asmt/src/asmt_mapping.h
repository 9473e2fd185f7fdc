// What an .asmt file's items mean: the mapping of its syntax (asmt_syntax.h) onto an
// Assembly, its placement and warnings. Private to the plugin.
#ifndef CONSTRAINT_ASMT_SRC_ASMT_MAPPING_H_
#define CONSTRAINT_ASMT_SRC_ASMT_MAPPING_H_

#include <string>

#include "asmt_syntax.h"
#include "constraint/asmt/asmt_file.h"

namespace constraint::asmt_internal {

// The assembly of `syntax` as ReadAsmtFile documents it; `path` only fills
// AsmtFile::path. Throws AsmtError (without the path) on what cannot be mapped.
AsmtFile MapAsmt(const AsmtSyntax& syntax, const std::string& path, const AsmtReadOptions& options);

}  // namespace constraint::asmt_internal

#endif  // CONSTRAINT_ASMT_SRC_ASMT_MAPPING_H_
