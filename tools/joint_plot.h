#ifndef CONSTRAINT_TOOLS_JOINT_PLOT_H_
#define CONSTRAINT_TOOLS_JOINT_PLOT_H_

#include "constraint/status.h"
#include "joint_plot_options.h"
#include "plot_data.h"

namespace constraint::cli {

/// Whether this build can draw plots (PLplot with its cairo drivers); false when it was
/// configured without PLplot, and DrawJointPlot then says so.
bool JointPlotAvailable();

/// Draws the input–output relations of a solution set, as in the thesis's Figs. 4.3–4.14,
/// into options.out: one panel per variable other than the input (the input alone when
/// it is the only variable), that variable against the input. Each box is drawn as the
/// point at its centre, coloured by component, verified boxes darker; isolated solutions
/// are black crosses. Angles are in degrees wrapped to (−180, 180] (a box is wrapped at
/// its centre, so one straddling ±180 lands on one side), lengths in the file's units.
/// PNG through PLplot's pngcairo driver, SVG through svgcairo, by the file's extension.
///
/// Errors (invalid options, an unwritable file, a missing PLplot driver) come back as a
/// one-line Status naming the file or field; the output file is then removed. PLplot
/// keeps global state: calls are serialized with each other, and must not overlap other
/// PLplot use in the process. PLplot ends the process itself on an internal error
/// (plexit); that prints one line and exits with status 4, and every input that could
/// cause it is checked first.
Status DrawJointPlot(const PlotData& data, const JointPlotOptions& options);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_JOINT_PLOT_H_
