#ifndef CONSTRAINT_TOOLS_IK_COMMAND_H_
#define CONSTRAINT_TOOLS_IK_COMMAND_H_

#include <string>

namespace constraint::cli {

/// `constraint ik ARM.json --targets TARGETS.json [--threads N] [--json OUT] [-q]`
/// (README, "Robot inverse kinematics").
struct IkArgs {
  std::string arm;
  std::string targets;
  int threads = 1;
  std::string json_out;
  bool quiet = false;
};

/// Exit status: 0 solved (whatever each target's answer), 2 bad input, 3 cannot write.
int RunIk(const IkArgs& args);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_IK_COMMAND_H_
