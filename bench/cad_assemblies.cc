// CAD-scale assemblies through the CAD path (README, "The CAD path"): generated
// assemblies of N bolted parts, K four-bars (driven or not) and H free hinges, each
// solved at its placement, beside one four-bar alone solved in the same process, and
// the .asmt files of data/asmt. Prints time (median of the repeats), boxes, parts,
// dimension and resident memory after the solve; times compare only within one run.
//
//   cad_assemblies [--repeats R] [--seed S]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "constraint/asmt/asmt_file.h"
#include "constraint/host/assembly_session.h"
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

struct Generated {
  Problem problem;
  std::string label;
};

// N bolted parts (each fixed to the previous one, the first to the ground), K four-bars
// on the ground (crank driven when `driven`), H hinges on random bolted parts.
Generated Generate(int bolted, int linkages, int hinges, bool driven, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-2.5, 2.5), unit(0, 1);
  AssemblyBuilder b;
  std::vector<Mat4> placement;
  b.AddBody({"ground", true});
  placement.push_back(Mat4::Identity());
  std::vector<Mat4> bolted_pose;
  for (int i = 0; i < bolted; ++i) {
    const std::string name = fmt::format("plate{}", i);
    const std::string parent = i == 0 ? "ground" : fmt::format("plate{}", i - 1);
    b.AddBody({name});
    b.AddJoint({fmt::format("bolt{}", i), JointType::kFixed, parent, At(0.5, 0, 0.1), name, At(0), {}});
    const Mat4 pose = (i == 0 ? Mat4::Identity() : bolted_pose.back()) * Trans(0.5, 0, 0.1);
    bolted_pose.push_back(pose);
    placement.push_back(pose);
  }
  for (int k = 0; k < linkages; ++k) {
    // Grashof four-bar (crank 1, coupler 3, rocker 2.5, ground 3.5) at y = 10 + 10k.
    const double c = 1, l = 3, r = 2.5, g = 3.5, y0 = 10.0 + 10.0 * k;
    const std::string t = fmt::format("bar{}.", k);
    b.AddBody({t + "crank"}).AddBody({t + "coupler"}).AddBody({t + "rocker"});
    const double phi = angle(rng);
    std::vector<JointVariableSetting> crank;
    if (driven) crank.push_back({.value = phi});
    b.AddJoint({t + "A", JointType::kRevolute, "ground", At(0, y0), t + "crank", At(0), crank});
    b.AddJoint({t + "B", JointType::kRevolute, t + "crank", At(c), t + "coupler", At(0), {}});
    b.AddJoint({t + "C", JointType::kRevolute, t + "coupler", At(l), t + "rocker", At(r), {}});
    b.AddJoint({t + "D", JointType::kRevolute, "ground", At(g, y0), t + "rocker", At(0), {}});
    const Eigen::Vector2d a(0, y0), d(g, y0), bp = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const double dist = (d - bp).norm(), along = (l * l - r * r + dist * dist) / (2 * dist);
    const Eigen::Vector2d u = (d - bp) / dist, n(-u.y(), u.x());
    const Eigen::Vector2d cp = bp + along * u + (unit(rng) < 0.5 ? 1 : -1) * std::sqrt(l * l - along * along) * n;
    placement.push_back(Trans(a.x(), a.y(), 0) * RotZ(phi));
    placement.push_back(Trans(bp.x(), bp.y(), 0) * RotZ(std::atan2((cp - bp).y(), (cp - bp).x())));
    placement.push_back(Trans(d.x(), d.y(), 0) * RotZ(std::atan2((cp - d).y(), (cp - d).x())));
  }
  for (int h = 0; h < hinges; ++h) {
    const int on = bolted > 0 ? static_cast<int>(unit(rng) * bolted) % bolted : -1;
    const std::string parent = on < 0 ? "ground" : fmt::format("plate{}", on);
    const std::string name = fmt::format("flap{}", h);
    b.AddBody({name});
    b.AddJoint({fmt::format("hinge{}", h), JointType::kRevolute, parent, At(0, 0.2), name, At(0), {}});
    placement.push_back((on < 0 ? Mat4::Identity() : bolted_pose[static_cast<size_t>(on)]) *
                        Trans(0, 0.2, 0) * RotZ(angle(rng)));
  }
  StatusOr<Assembly> built = b.Build();
  if (!built.ok()) {
    fmt::print(stderr, "cad_assemblies: generator: {}\n", built.status().message());
    std::exit(1);
  }
  Generated g;
  g.problem.name = "generated";
  g.problem.assembly = std::move(built).value();
  g.problem.placement = std::move(placement);
  g.label = fmt::format("{} bolted, {} {}four-bars, {} hinges", bolted, linkages, driven ? "driven " : "", hinges);
  return g;
}

double ResidentMb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long pages = 0, resident = 0;
  const int read = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return read == 2 ? resident * 4096.0 / 1e6 : 0.0;
}

struct Row {
  double median_s = 0;
  SolveReport report;
  bool ok = false;
  std::string error;
};

Row Measure(const Problem& p, int repeats) {
  std::vector<double> times;
  Row row;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!report.ok()) {
      row.error = report.status().message();
      return row;
    }
    row.report = std::move(report).value();
  }
  std::sort(times.begin(), times.end());
  row.median_s = times[times.size() / 2];
  row.ok = true;
  return row;
}

void Print(const std::string& label, const Row& row, double baseline_s) {
  if (!row.ok) {
    fmt::print("{:<48} ERROR {}\n", label, row.error);
    return;
  }
  int certified = 0;
  for (const PartReport& p : row.report.parts) certified += !p.modes.empty() && p.modes.front().certified;
  fmt::print("{:<48} {:>10.4f} {:>7.1f}x {:>9} {:>6} {:>5} {:>4} {:>9} {:>8.1f}\n", label, row.median_s,
             baseline_s > 0 ? row.median_s / baseline_s : 1.0, row.report.summary.processed_boxes,
             row.report.parts.size(), certified, row.report.solutions.dimension,
             row.report.summary.complete() ? "complete" : "INCOMPL", ResidentMb());
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--seed" && i + 1 < argc) {
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    } else {
      fmt::print(stderr, "cad_assemblies: unknown argument '{}'\nusage: cad_assemblies [--repeats R] [--seed S]\n", a);
      return 2;
    }
  }
  std::mt19937 rng(seed);
  fmt::print("{:<48} {:>10} {:>8} {:>9} {:>6} {:>5} {:>4} {:>9} {:>8}\n", "case", "median [s]", "ratio",
             "boxes", "parts", "cert", "dim", "search", "RSS [MB]");
  const Generated one = Generate(0, 1, 0, true, rng);
  const Row base = Measure(one.problem, repeats);
  Print("one four-bar (baseline)", base, 0);
  const double baseline = base.median_s;
  const std::vector<std::tuple<int, int, int, bool>> cases = {
      {500, 10, 20, true}, {500, 10, 20, false}, {5000, 100, 200, true}, {5000, 100, 200, false}};
  for (const auto& [n, k, h, driven] : cases) {
    const Generated g = Generate(n, k, h, driven, rng);
    Print(g.label, Measure(g.problem, repeats), baseline);
  }
  // The host's loop: a session solved once, then drag steps of one linkage's crank.
  fmt::print("\nA host session (500 bolted, 10 driven four-bars, 20 hinges): solve, then drag steps of "
             "bar0's crank by 0.01 rad\n");
  {
    const Generated g = Generate(500, 10, 20, true, rng);
    StatusOr<AssemblySession> session = AssemblySession::Create(*g.problem.assembly);
    if (!session.ok() || !session->SetPlacement(g.problem.placement).ok()) {
      fmt::print("session: {}\n", session.ok() ? "bad placement" : session.status().message());
      return 1;
    }
    auto t0 = std::chrono::steady_clock::now();
    const Status solved = session->Solve();
    const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!solved.ok()) {
      fmt::print("session solve: {}\n", solved.message());
      return 1;
    }
    const size_t modes = session->modes().size(), parts = session->parts().size();
    double value = 0.0;
    for (size_t i = 0; i < session->assembly().joints().size(); ++i) {
      if (session->assembly().joints()[i].name == "bar0.A") value = *session->assembly().joints()[i].setting(0).value;
    }
    std::vector<double> steps;
    for (int r = 0; r < std::max(repeats, 5); ++r) {
      value += 0.01;
      t0 = std::chrono::steady_clock::now();
      StatusOr<DragResult> drag = session->Drag("bar0.A.theta", value);
      steps.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!drag.ok()) {
        fmt::print("drag: {}\n", drag.status().message());
        return 1;
      }
    }
    std::sort(steps.begin(), steps.end());
    fmt::print("  solve {:.4f} s ({} modes, {} parts); drag step median {:.6f} s, slowest {:.6f} s\n", solve_s,
               modes, parts, steps[steps.size() / 2], steps.back());
  }

  fmt::print("\nThe files of data/asmt (goal: each under 0.1 s):\n");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(CONSTRAINT_DATA_DIR "/asmt")) {
    if (e.path().extension() == ".asmt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& f : files) {
    StatusOr<AsmtFile> file = ReadAsmtFile(f.string());
    if (!file.ok()) {
      fmt::print("{:<48} refused: {}\n", f.filename().string(), file.status().message().substr(0, 90));
      continue;
    }
    const Problem p = ToProblem(*file);
    Print(f.filename().string(), Measure(p, repeats), baseline);
  }
  return 0;
}
