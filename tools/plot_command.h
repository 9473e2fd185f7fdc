#ifndef CONSTRAINT_TOOLS_PLOT_COMMAND_H_
#define CONSTRAINT_TOOLS_PLOT_COMMAND_H_

#include <string>
#include <utility>

#include "constraint/status.h"

namespace constraint::cli {

/// The arguments of `constraint plot`, as given on the command line.
struct PlotArgs {
  std::string result;  ///< The result file (constraint solve --json).
  std::string input;   ///< Empty: the first variable.
  std::string out;     ///< Empty: `result` with the extension .png.
  std::string size = "1200x900";
};

/// Width and height in pixels from "WxH" (e.g. "1200x900"), each side in
/// [JointPlotOptions::kMinSide, kMaxSide]; an error names --size.
StatusOr<std::pair<int, int>> ParsePlotSize(const std::string& text);

/// Runs `constraint plot`: returns the exit status — 0 when the plot is written, 2 on bad
/// input (the file, --input, --size, -o), 3 if the plot could not be drawn — with a
/// one-line reason on stderr.
int RunPlot(const PlotArgs& args);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_PLOT_COMMAND_H_
