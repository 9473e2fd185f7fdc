#ifndef CONSTRAINT_TOOLS_JOINT_PLOT_OPTIONS_H_
#define CONSTRAINT_TOOLS_JOINT_PLOT_OPTIONS_H_

#include <string>

#include "plot_data.h"

namespace constraint::cli {

/// The image formats DrawJointPlot writes, chosen by the output file's extension.
enum class PlotFormat { kPng, kSvg };

/// What DrawJointPlot draws and where; the defaults are those of `constraint plot`.
/// A plain value type.
struct JointPlotOptions {
  static constexpr int kMinSide = 64;
  static constexpr int kMaxSide = 16384;

  std::string input;  ///< The variable on every panel's x axis; empty: the first one.
  std::string out;    ///< The image file: ".png" or ".svg" (case-insensitive).
  int width = 1200;   ///< Pixels (SVG: points), in [kMinSide, kMaxSide].
  int height = 900;

  /// Whether these options can plot `data`; if not, a one-line reason in `*why` that
  /// names the field (input, out, width, height) or the data's file.
  bool IsValid(const PlotData& data, std::string* why) const;
  /// The input variable's index in data.variables. @pre IsValid(data).
  size_t InputIndex(const PlotData& data) const;
};

/// The format for the output path `out`, by its extension; an error names the path.
StatusOr<PlotFormat> PlotFormatFor(const std::string& out);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_JOINT_PLOT_OPTIONS_H_
