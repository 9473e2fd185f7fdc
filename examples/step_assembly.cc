// Loads a STEP assembly and its joints side file, finds every assembly mode (the one
// nearest the file's placement first), prints them and writes one repositioned STEP file
// per mode: the STEP plugin's round trip.
//
//   step_assembly MODEL.step JOINTS.json [OUT_PREFIX]   → OUT_PREFIX-mode1.step, …
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/host/assembly_session.h"
#include "constraint/step/joint_file.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"

int main(int argc, char** argv) {
  using namespace constraint;
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: %s MODEL.step JOINTS.json [OUT_PREFIX]\n", argv[0]);
    return 2;
  }
  const std::string prefix = argc == 4 ? argv[3] : "mode";
  StatusOr<step::StepAssembly> model = step::ReadStepAssembly(argv[1]);
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.status().message().c_str());
    return 2;
  }
  std::printf("%s: %zu parts\n", argv[1], model->parts.size());
  for (const step::StepPart& part : model->parts) {
    const Eigen::Vector3d p = part.placement.topRightCorner<3, 1>();
    std::printf("  %-40s at (%g, %g, %g)\n", part.path.c_str(), p.x(), p.y(), p.z());
  }
  StatusOr<step::StepMechanism> mechanism = step::ReadJointFile(argv[2], *model);
  if (!mechanism.ok()) {
    std::fprintf(stderr, "%s\n", mechanism.status().message().c_str());
    return 2;
  }
  StatusOr<AssemblySession> session = AssemblySession::Create(mechanism->assembly);
  if (!session.ok()) {
    std::fprintf(stderr, "%s\n", session.status().message().c_str());
    return 2;
  }
  // The host's placement is the file's: a moving body's pose is its part's placement,
  // the ground is the world frame.
  Status status = session->SetPlacement(mechanism->poses);
  if (status.ok()) status = session->Solve();
  if (!status.ok()) {
    std::fprintf(stderr, "%s\n", status.message().c_str());
    return 2;
  }
  const AssemblyReport& report = *session->last_report().assembly;
  std::printf("%s\n%zu mode(s), nearest the file's placement first:\n", report.mobility.verdict.c_str(),
              session->modes().size());
  for (size_t m = 0; m < session->modes().size(); ++m) {
    const AssemblyMode& mode = session->modes()[m];
    std::printf("mode %zu (%s, distance %.6g):\n", m + 1, mode.certified ? "certified" : "unproven",
                mode.distance);
    for (size_t i = 0; i < mode.joint_values.size(); ++i) {
      std::printf("  %-16s %12.6f\n", report.joint_variables[i].name.c_str(), mode.joint_values[i]);
    }
    const std::string out = prefix + "-mode" + std::to_string(m + 1) + ".step";
    const std::vector<Eigen::Matrix4d> placements =
        step::PartPlacements(*model, *mechanism, mode.poses, report.pose_reference);
    status = step::WriteStepAssembly(*model, placements, out);
    if (!status.ok()) {
      std::fprintf(stderr, "%s\n", status.message().c_str());
      return 3;
    }
    std::printf("  written to %s\n", out.c_str());
  }
  return 0;
}
