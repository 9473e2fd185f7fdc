// Builds a slider-crank in code from bodies and joints, drives the crank, and prints
// every assembly mode with the pose of each body: the library's assembly entry point.
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "constraint/model/assembly.h"
#include "constraint/pipeline/solve_mechanism.h"

int main() {
  using namespace constraint;
  auto at = [](double x, double y, double z) {
    Frame f;
    f.origin = {x, y, z};
    return f;
  };
  Frame along_x;  // a slider moving along the world x axis
  along_x.z = {1, 0, 0};
  along_x.x = {0, 1, 0};

  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"rod"}).AddBody({"slider"});
  // Joint: name, type, body_a, frame on a, body_b, frame on b, per-variable settings.
  builder.AddJoint({"A", JointType::kRevolute, "ground", at(0, 0, 0), "crank", at(0, 0, 0),
                    {{.value = 0.4}}});  // the crank is driven at 0.4 rad
  builder.AddJoint({"B", JointType::kRevolute, "crank", at(1, 0, 0), "rod", at(0, 0, 0), {}});
  builder.AddJoint({"C", JointType::kRevolute, "rod", at(3, 0, 0), "slider", at(0, 0, 0), {}});
  builder.AddJoint({"S", JointType::kPrismatic, "ground", along_x, "slider", along_x,
                    {{.range = Range{-5, 5}}}});  // a sliding joint needs bounds
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) {
    std::fprintf(stderr, "%s\n", assembly.status().message().c_str());
    return 2;
  }

  SolverOptions options;  // sigma = 1e-4: isolated solutions
  StatusOr<SolveReport> report = SolveAssembly(*assembly, options);
  if (!report.ok()) {
    std::fprintf(stderr, "%s\n", report.status().message().c_str());
    return 2;
  }
  const AssemblyReport& result = *report->assembly;
  std::printf("%s\n", result.mobility.verdict.c_str());
  for (size_t s = 0; s < result.configurations.size(); ++s) {
    const Solution& solution = report->solutions.solutions[s];
    std::printf("mode %zu (%s):\n", s + 1, solution.certified ? "certified" : "unproven");
    const AssemblyConfiguration& c = result.configurations[s];
    for (size_t i = 0; i < c.joint_values.size(); ++i) {
      std::printf("  %-8s %10.6f\n", result.joint_variables[i].name.c_str(), c.joint_values[i]);
    }
    for (size_t b = 0; b < c.poses.size(); ++b) {
      const Eigen::Vector3d p = c.poses[b].topRightCorner<3, 1>();
      std::printf("  %-8s at (%9.6f, %9.6f, %9.6f)\n", result.bodies[b].c_str(), p.x(), p.y(), p.z());
    }
  }
  // Two modes: the slider on either side of the crank pin, at x = cos 0.4 ± √(9 − sin² 0.4).
  return result.configurations.size() == 2 ? 0 : 1;
}
