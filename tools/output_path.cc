#include "output_path.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace constraint::cli {

std::string CheckWritable(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string prefix = path + ": cannot write the " + what + ": ";
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return prefix + "is a directory";
  if (fs::exists(p, ec)) {
    return access(path.c_str(), W_OK) == 0 ? "" : prefix + std::strerror(errno);
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    return prefix + "the directory " + dir.string() + " does not exist";
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0) return prefix + std::strerror(errno);
  return "";
}

}  // namespace constraint::cli
