#include "joint_plot_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

namespace constraint::cli {

StatusOr<PlotFormat> PlotFormatFor(const std::string& out) {
  std::string ext = std::filesystem::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return PlotFormat::kPng;
  if (ext == ".svg") return PlotFormat::kSvg;
  return Status::Error(out + ": unsupported plot format " +
                       (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                       "; the file name must end in .png or .svg");
}

bool JointPlotOptions::IsValid(const PlotData& data, std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = std::move(message);
    return false;
  };
  if (data.variables.empty()) return fail(data.source + ": variables: there are none");
  if (data.boxes.empty() && data.solutions.empty()) {
    return fail(data.source + ": boxes, solutions: nothing to plot (no boxes and no solutions)");
  }
  if (!input.empty() &&
      std::find(data.variables.begin(), data.variables.end(), input) == data.variables.end()) {
    return fail(fmt::format("input: '{}' is not a variable of {} (its variables: {})", input,
                            data.source, fmt::join(data.variables, ", ")));
  }
  if (width < kMinSide || width > kMaxSide) {
    return fail(fmt::format("width: {} pixels is outside [{}, {}]", width, kMinSide, kMaxSide));
  }
  if (height < kMinSide || height > kMaxSide) {
    return fail(fmt::format("height: {} pixels is outside [{}, {}]", height, kMinSide, kMaxSide));
  }
  if (out.empty()) return fail("out: no output file given");
  if (StatusOr<PlotFormat> format = PlotFormatFor(out); !format.ok()) {
    return fail(format.status().message());
  }
  return true;
}

size_t JointPlotOptions::InputIndex(const PlotData& data) const {
  if (input.empty()) return 0;
  return static_cast<size_t>(
      std::find(data.variables.begin(), data.variables.end(), input) - data.variables.begin());
}

}  // namespace constraint::cli
