#ifndef CONSTRAINT_TESTS_TEST_SUPPORT_H_
#define CONSTRAINT_TESTS_TEST_SUPPORT_H_

#include <string>

#include <gtest/gtest.h>

#include "constraint/io/mechanism_file.h"

namespace constraint::testing {

inline std::string DataPath(const std::string& relative) {
  return std::string(CONSTRAINT_DATA_DIR) + "/" + relative;
}

/// Reads data/mechanisms/<name>.json, failing the test on an error.
inline MechanismFile LoadMechanism(const std::string& name) {
  StatusOr<MechanismFile> file = ReadMechanismFile(DataPath("mechanisms/" + name + ".json"));
  EXPECT_TRUE(file.ok()) << file.status().message();
  return file.ok() ? file.value() : MechanismFile{};
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_TEST_SUPPORT_H_
