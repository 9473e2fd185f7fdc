#include "plot_command.h"

#include <charconv>
#include <filesystem>
#include <string_view>
#include <tuple>

#include <fmt/format.h>

#include "joint_plot.h"
#include "joint_plot_options.h"
#include "output_path.h"
#include "plot_data.h"

namespace constraint::cli {
namespace {

bool ParseSide(std::string_view text, int* side) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *side);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

StatusOr<std::pair<int, int>> ParsePlotSize(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  int width = 0, height = 0;
  if (x == std::string::npos || !ParseSide(std::string_view(text).substr(0, x), &width) ||
      !ParseSide(std::string_view(text).substr(x + 1), &height)) {
    return Status::Error(fmt::format(
        "--size: expected WIDTHxHEIGHT in pixels (e.g. 1200x900), got '{}'", text));
  }
  constexpr int lo = JointPlotOptions::kMinSide, hi = JointPlotOptions::kMaxSide;
  if (width < lo || width > hi || height < lo || height > hi) {
    return Status::Error(
        fmt::format("--size: {}: each side must be in [{}, {}] pixels", text, lo, hi));
  }
  return std::pair{width, height};
}

int RunPlot(const PlotArgs& args) {
  StatusOr<PlotData> data = ReadPlotData(args.result);
  if (!data.ok()) {
    fmt::print(stderr, "constraint: {}\n", data.status().message());
    return 2;
  }
  StatusOr<std::pair<int, int>> size = ParsePlotSize(args.size);
  if (!size.ok()) {
    fmt::print(stderr, "constraint: {}\n", size.status().message());
    return 2;
  }
  JointPlotOptions options;
  options.input = args.input;
  options.out = args.out.empty()
                    ? std::filesystem::path(args.result).replace_extension(".png").string()
                    : args.out;
  std::tie(options.width, options.height) = *size;
  std::string why;
  if (!options.IsValid(*data, &why)) {
    fmt::print(stderr, "constraint: {}\n", why);
    return 2;
  }
  if (const std::string bad = CheckWritable(options.out, "plot"); !bad.empty()) {
    fmt::print(stderr, "constraint: {}\n", bad);
    return 2;
  }
  const Status drawn = DrawJointPlot(*data, options);
  if (!drawn.ok()) {
    fmt::print(stderr, "constraint: {}\n", drawn.message());
    return 3;
  }
  const std::string& input = data->variables[options.InputIndex(*data)];
  fmt::print("Wrote {} ({}x{}): every variable against {}; {} box{}, {} isolated solution{}\n",
             options.out, options.width, options.height, input, data->boxes.size(),
             data->boxes.size() == 1 ? "" : "es", data->solutions.size(),
             data->solutions.size() == 1 ? "" : "s");
  return 0;
}

}  // namespace constraint::cli
