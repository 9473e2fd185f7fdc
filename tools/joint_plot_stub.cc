// DrawJointPlot in a build without PLplot (CONSTRAINT_WITH_PLPLOT off or PLplot missing).
#include "joint_plot.h"

namespace constraint::cli {

bool JointPlotAvailable() { return false; }

Status DrawJointPlot(const PlotData& data, const JointPlotOptions& options) {
  std::string why;
  if (!options.IsValid(data, &why)) return Status::Error(why);
  return Status::Error(options.out + ": plotting is not available: this build has no PLplot "
                       "(install libplplot-dev and plplot-driver-cairo, then reconfigure)");
}

}  // namespace constraint::cli
