#ifndef CONSTRAINT_TESTS_TEST_SUPPORT_H_
#define CONSTRAINT_TESTS_TEST_SUPPORT_H_

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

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

/// A general 6R arm (no two axes parallel or meeting) whose roots the certificate and
/// Krawczyk tests pose by forward kinematics.
inline DhChain TwistedChain() {
  DhChain chain;
  const double alphas[] = {0.9, -1.3, 0.4, 1.7, -0.6, 1.1};
  const double as[] = {0.4, 0.9, 0.2, 0.7, 0.3, 0.5};
  for (int i = 0; i < 6; ++i) chain.links.push_back(DhLink::Revolute(0.1 * i, alphas[i], as[i]));
  return chain;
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

/// Records the shares a progress callback receives, and whether two calls overlapped.
/// Must outlive the calls of its Callback().
class ProgressLog {
 public:
  std::function<void(double)> Callback() {
    return [this](double share) {
      if (inside_.fetch_add(1) != 0) overlapped_ = true;
      shares_.push_back(share);
      inside_.fetch_sub(1);
    };
  }
  const std::vector<double>& shares() const { return shares_; }
  /// "" when every share was in [0, 1], none fell below the one before, and no two
  /// calls overlapped; else what went wrong.
  std::string Problems() const {
    if (overlapped_) return "two calls overlapped";
    for (size_t i = 0; i < shares_.size(); ++i) {
      if (!(shares_[i] >= 0.0 && shares_[i] <= 1.0)) {
        return "share " + std::to_string(shares_[i]) + " outside [0, 1]";
      }
      if (i > 0 && shares_[i] < shares_[i - 1]) {
        return "share " + std::to_string(shares_[i]) + " after " + std::to_string(shares_[i - 1]);
      }
    }
    return "";
  }
  bool ReachedOne() const { return !shares_.empty() && shares_.back() == 1.0; }
  /// Whether some share lay strictly between 0 and 1: reported on the way, not only at
  /// the end.
  bool ReportedOnTheWay() const {
    return std::any_of(shares_.begin(), shares_.end(), [](double s) { return s > 0.0 && s < 1.0; });
  }

 private:
  std::vector<double> shares_;
  std::atomic<int> inside_{0};
  std::atomic<bool> overlapped_{false};
};

/// Runs `action` on a thread of its own after `seconds`; joined when destroyed.
class RunLater {
 public:
  RunLater(double seconds, std::function<void()> action)
      : thread_([seconds, action = std::move(action)] {
          std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
          action();
        }) {}
  ~RunLater() { thread_.join(); }
  RunLater(const RunLater&) = delete;
  RunLater& operator=(const RunLater&) = delete;

 private:
  std::thread thread_;
};

/// Wall-clock seconds `action` takes.
inline double SecondsTaken(const std::function<void()>& action) {
  const auto start = std::chrono::steady_clock::now();
  action();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_TEST_SUPPORT_H_
