#ifndef CONSTRAINT_TESTS_TEST_SUPPORT_H_
#define CONSTRAINT_TESTS_TEST_SUPPORT_H_

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "constraint/io/mechanism_file.h"

namespace constraint::testing {

inline std::string DataPath(const std::string& relative) {
  return std::string(CONSTRAINT_DATA_DIR) + "/" + relative;
}

/// Reads data/mechanisms/<name>.json, failing the test on an error.
inline Problem LoadMechanism(const std::string& name) {
  StatusOr<Problem> file = ReadMechanismFile(DataPath("mechanisms/" + name + ".json"));
  EXPECT_TRUE(file.ok()) << file.status().message();
  return file.ok() ? file.value() : Problem{};
}

/// A fresh directory under the system temporary directory, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("constraint_tests-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to the file `name` in the directory and returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return Path(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_TEST_SUPPORT_H_
