#ifndef CONSTRAINT_TOOLS_PLOT_DATA_H_
#define CONSTRAINT_TOOLS_PLOT_DATA_H_

#include <string>
#include <vector>

#include "constraint/status.h"

namespace constraint::cli {

/// One box of a result file, in joint space: angles in radians (an angle interval may
/// run past π and is read modulo 2π), lengths in length units.
struct PlotBox {
  std::vector<double> lo;
  std::vector<double> hi;
  bool verified = false;
  bool certified = false;
  int component = 0;  ///< The file's "component"; 0 when the file has none.
};

/// An isolated solution: its joint values in the order of PlotData::variables.
struct PlotSolution {
  std::vector<double> values;
  bool certified = false;
};

/// The part of a result file (`constraint solve --json`) that a plot draws. A plain
/// value type; every box and solution has one value per variable.
struct PlotData {
  std::string source;  ///< Where the data came from (a path), for messages and titles.
  std::string name;    ///< The mechanism's name; may be empty.
  std::vector<std::string> variables;
  int dimension = -1;  ///< Estimated dimension of the solution set; -1 if empty or absent.
  std::vector<PlotBox> boxes;
  std::vector<PlotSolution> solutions;
};

/// Reads the result file at `path`. An error is one line naming the file and the field,
/// e.g. "r.json: boxes[3].lo: expected an array of 4 numbers".
StatusOr<PlotData> ReadPlotData(const std::string& path);

/// Parses result-file JSON `text`; `source` names it in messages.
StatusOr<PlotData> ParsePlotData(const std::string& text, const std::string& source);

/// Whether the variable `name` is an angle (radians): "theta1", "j1.theta", "j.theta2";
/// the others ("d1", "j.d") are lengths.
bool IsAngleVariable(const std::string& name);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_PLOT_DATA_H_
