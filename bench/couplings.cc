// Couplings through the CAD path (README, "Couplings"): a gear train that closes a
// four-bar, a slider-crank whose crank is a pinion on the slider's rack, and a screw
// press (a screw driving a plate that slides without turning), each solved at its
// placement with its couplings and with them dropped. Prints the time (median of the
// repeats), the parts' dimension and the modes; times compare only within one run.
//
//   couplings [--repeats R]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "constraint/pipeline/solve_mechanism.h"

namespace {

using namespace constraint;
using Mat4 = Eigen::Matrix4d;

Mat4 RotZ(double a) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a), m(0, 1) = -std::sin(a), m(1, 0) = std::sin(a), m(1, 1) = std::cos(a);
  return m;
}
Mat4 Trans(double x, double y, double z) {
  Mat4 m = Mat4::Identity();
  m(0, 3) = x, m(1, 3) = y, m(2, 3) = z;
  return m;
}
Frame At(double x, double y = 0, double z = 0) {
  Frame f;
  f.origin = {x, y, z};
  return f;
}
Frame AlongX() {
  Frame f;
  f.z = {1, 0, 0};
  f.x = {0, 0, -1};
  return f;
}

struct Case {
  std::string name;
  AssemblyBuilder with;     // with its couplings
  AssemblyBuilder without;  // the same joints, no couplings
  std::vector<Mat4> placement;
};

void Both(Case* c, auto&& add) {
  add(&c->with, true);
  add(&c->without, false);
}

// A four-bar whose crank drives its rocker through two idler gears on the ground.
Case GearTrain() {
  const double c = 1.0, l = 3.0, r = 2.5, g = 3.5, phi = 0.9;
  const Eigen::Vector2d a(0, 0), d(g, 0);
  const Eigen::Vector2d bp = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double dist = (d - bp).norm();
  const double along = (l * l - r * r + dist * dist) / (2 * dist);
  const double h = std::sqrt(l * l - along * along);
  const Eigen::Vector2d u = (d - bp) / dist, n(-u.y(), u.x());
  const Eigen::Vector2d p = bp + along * u + h * n;
  const double coupler = std::atan2((p - bp).y(), (p - bp).x()), rocker = std::atan2((p - d).y(), (p - d).x());
  Case k;
  k.name = "gear train (four-bar, 2 idlers)";
  Both(&k, [&](AssemblyBuilder* b, bool coupled) {
    b->AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
    b->AddBody({"idler1"}).AddBody({"idler2"});
    b->AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
    b->AddJoint({"B", JointType::kRevolute, "crank", At(c), "coupler", At(0), {}});
    b->AddJoint({"C", JointType::kRevolute, "coupler", At(l), "rocker", At(r), {}});
    b->AddJoint({"D", JointType::kRevolute, "ground", At(g), "rocker", At(0), {}});
    b->AddJoint({"I1", JointType::kRevolute, "ground", At(1, -2), "idler1", At(0), {}});
    b->AddJoint({"I2", JointType::kRevolute, "ground", At(2.5, -2), "idler2", At(0), {}});
    if (!coupled) return;
    b->AddCoupling({"m1", CouplingKind::kGear, "A", 0, "I1", 0, -2.0, std::nullopt});
    b->AddCoupling({"m2", CouplingKind::kGear, "I1", 0, "I2", 0, -1.0, std::nullopt});
    b->AddCoupling({"m3", CouplingKind::kGear, "I2", 0, "D", 0, -0.25, std::nullopt});
  });
  k.placement = {Mat4::Identity(), RotZ(phi), Trans(bp.x(), bp.y(), 0) * RotZ(coupler),
                 Trans(g, 0, 0) * RotZ(rocker), Trans(1, -2, 0) * RotZ(0.3), Trans(2.5, -2, 0) * RotZ(-1.2)};
  return k;
}

// A slider-crank whose crank is a pinion on a rack cut into the slider.
Case RackAndPinion() {
  const double c = 1.0, l = 3.0, phi = 0.7, radius = 0.8;
  const double xs = c * std::cos(phi) + std::sqrt(l * l - c * c * std::sin(phi) * std::sin(phi));
  const double coupler = std::atan2(-c * std::sin(phi), xs - c * std::cos(phi));
  Case k;
  k.name = "rack and pinion (slider-crank)";
  Both(&k, [&](AssemblyBuilder* b, bool coupled) {
    b->AddBody({"ground", true}).AddBody({"crank"}).AddBody({"rod"}).AddBody({"slider"});
    b->AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
    b->AddJoint({"B", JointType::kRevolute, "crank", At(c), "rod", At(0), {}});
    b->AddJoint({"C", JointType::kRevolute, "rod", At(l), "slider", At(0), {}});
    Joint slide{"S", JointType::kPrismatic, "ground", AlongX(), "slider", AlongX(), {}};
    slide.variables = {{.range = Range{-10, 10}}};
    b->AddJoint(slide);
    if (coupled) b->AddCoupling({"teeth", CouplingKind::kRackPinion, "A", 0, "S", 0, radius, std::nullopt});
  });
  k.placement = {Mat4::Identity(), RotZ(phi),
                 Trans(c * std::cos(phi), c * std::sin(phi), 0) * RotZ(coupler), Trans(xs, 0, 0)};
  return k;
}

// A screw turning in the frame (cylindrical, its slide coupled to its turn) pushing a
// plate that slides on the frame without turning (revolute to the screw, prismatic to
// the frame, coaxial).
Case ScrewPress() {
  const double theta = 0.5, lift = 0.3, pitch = 0.2;
  Case k;
  k.name = "screw press";
  Both(&k, [&](AssemblyBuilder* b, bool coupled) {
    b->AddBody({"frame", true}).AddBody({"screw"}).AddBody({"plate"});
    Joint thread{"T", JointType::kCylindrical, "frame", At(0), "screw", At(0), {}};
    thread.variables = {{}, {.range = Range{-10, 10}}};
    b->AddJoint(thread);
    b->AddJoint({"R", JointType::kRevolute, "screw", At(0), "plate", At(0), {}});
    Joint guide{"G", JointType::kPrismatic, "frame", At(0), "plate", At(0), {}};
    guide.variables = {{.range = Range{-10, 10}}};
    b->AddJoint(guide);
    if (coupled) b->AddCoupling({"thread", CouplingKind::kScrew, "T", 0, "T", 1, pitch / (2 * std::numbers::pi), std::nullopt});
  });
  k.placement = {Mat4::Identity(), Trans(0, 0, lift) * RotZ(theta), Trans(0, 0, lift)};
  return k;
}

struct Run {
  double seconds = 0;
  int dimension = 0;
  size_t modes = 0;
  bool ok = false;
};

Run Solve(const AssemblyBuilder& builder, const std::vector<Mat4>& placement, int repeats) {
  Run run;
  StatusOr<Assembly> a = builder.Build();
  if (!a.ok()) {
    std::fprintf(stderr, "%s\n", a.status().message().c_str());
    return run;
  }
  Problem p;
  p.name = "bench";
  p.assembly = *a;
  p.placement = placement;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!report.ok()) {
      std::fprintf(stderr, "%s\n", report.status().message().c_str());
      return run;
    }
    run.ok = report->summary.complete();
    run.dimension = report->solutions.dimension;
    run.modes = 0;
    for (const PartReport& part : report->parts) run.modes += part.modes.size();
  }
  std::sort(times.begin(), times.end());
  run.seconds = times[times.size() / 2];
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: couplings [--repeats R]\n");
      return 2;
    }
  }
  fmt::print("{:<34} {:>12} {:>5} {:>6}   {:>12} {:>5} {:>6}\n", "assembly", "coupled [s]", "dim", "modes",
             "dropped [s]", "dim", "modes");
  for (Case c : {GearTrain(), RackAndPinion(), ScrewPress()}) {
    const Run with = Solve(c.with, c.placement, repeats);
    const Run without = Solve(c.without, c.placement, repeats);
    fmt::print("{:<34} {:>12.6f} {:>5} {:>6}   {:>12.6f} {:>5} {:>6}{}\n", c.name, with.seconds, with.dimension,
               with.modes, without.seconds, without.dimension, without.modes,
               with.ok && without.ok ? "" : "  (incomplete)");
  }
  return 0;
}
