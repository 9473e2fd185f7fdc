// Robot inverse kinematics in batches (README, "Robot inverse kinematics"): per arm, an
// IkSolver built once, then random reachable targets (forward kinematics of random joint
// values) solved on one thread and on two, beside the whole pipeline (planner included)
// on the same targets. Prints microseconds per target, solutions per target, how many
// were certified, whether the planted joint values were among them, and the targets
// with unresolved clusters (near a singularity: a solution may be missing there, and
// the result says so).
//
//   ik_batch [--targets N] [--seed S]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/ik_solver.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace {

using namespace constraint;

std::vector<double> RandomJoints(const DhChain& arm, std::mt19937* rng) {
  std::vector<double> q;
  auto draw = [&](const Range& r) { return std::uniform_real_distribution<double>(r.lo, r.hi)(*rng); };
  for (const DhLink& link : arm.links) {
    if (link.theta_varies()) q.push_back(draw(link.theta_range.value_or(Range{-3.1, 3.1})));
    if (link.d_varies()) q.push_back(draw(*link.d_range));
  }
  return q;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  int count = 2000;
  unsigned seed = 1;
  double krawczyk = -1;  // IkOptions' default
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--targets" && i + 1 < argc) {
      count = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--krawczyk" && i + 1 < argc) {
      krawczyk = std::atof(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    } else {
      fmt::print(stderr, "ik_batch: unknown argument '{}'\nusage: ik_batch [--targets N] [--seed S] [--krawczyk WIDTH]\n", a);
      return 2;
    }
  }
  std::mt19937 rng(seed);
  std::vector<std::pair<std::string, DhChain>> arms;
  for (const char* name : {"puma560-ik", "ur5-ik", "stanford-arm-ik"}) {
    StatusOr<Problem> p = ReadMechanismFile(std::string(CONSTRAINT_DATA_DIR) + "/mechanisms/" + name + ".json");
    if (!p.ok()) {
      fmt::print(stderr, "{}\n", p.status().message());
      return 1;
    }
    arms.emplace_back(name, p->chain);
  }
  std::uniform_real_distribution<double> length(-1.0, 1.0), angle(-std::numbers::pi, std::numbers::pi);
  for (int a = 0; a < 3; ++a) {
    DhChain arm;
    for (int i = 0; i < 6; ++i) arm.links.push_back(DhLink::Revolute(length(rng), angle(rng), length(rng)));
    arms.emplace_back(fmt::format("random 6R #{}", a + 1), arm);
  }
  fmt::print("{} random reachable targets per arm; microseconds per target: the batch's mean on one\n"
             "thread and two, the median target, and the median of the whole pipeline (planner\n"
             "included) on the first 50 targets\n", count);
  fmt::print("{:<18} {:>9} {:>10} {:>10} {:>7} {:>10} {:>10} {:>8} {:>8} {:>9} {:>5}  {}\n", "arm", "build ms",
             "1 thread", "2 threads", "speedup", "median", "pipeline", "sol/tgt", "cert %", "planted", "unres", "plan");
  for (const auto& [name, arm] : arms) {
    auto t0 = std::chrono::steady_clock::now();
    IkOptions options;
    if (krawczyk >= 0) options.krawczyk_width = krawczyk;
    StatusOr<IkSolver> solver = IkSolver::Create(arm, options);
    const double build_s = Seconds(t0);
    if (!solver.ok()) {
      fmt::print("{:<18} {}\n", name, solver.status().message());
      continue;
    }
    std::vector<Eigen::Matrix4d> targets;
    std::vector<std::vector<double>> planted;
    for (int t = 0; t < count; ++t) {
      planted.push_back(RandomJoints(arm, &rng));
      targets.push_back(ForwardKinematics(arm, planted.back()));
    }
    t0 = std::chrono::steady_clock::now();
    const std::vector<StatusOr<IkResult>> one = solver->SolveBatch(targets, 1);
    const double one_s = Seconds(t0);
    std::vector<double> each;
    for (const StatusOr<IkResult>& r : one) {
      if (r.ok()) each.push_back(r->time_s);
    }
    std::sort(each.begin(), each.end());
    const double median_s = each.empty() ? 0.0 : each[each.size() / 2];
    t0 = std::chrono::steady_clock::now();
    const std::vector<StatusOr<IkResult>> two = solver->SolveBatch(targets, 2);
    const double two_s = Seconds(t0);
    size_t solutions = 0, certified = 0, found = 0, unresolved = 0;
    std::vector<std::string> missed;  // targets whose planted joint values were not found
    for (size_t t = 0; t < one.size(); ++t) {
      if (!one[t].ok()) continue;
      unresolved += one[t]->unresolved_clusters > 0;
      bool hit = false;
      for (const IkSolution& s : one[t]->solutions) {
        ++solutions;
        certified += s.certified;
        double d = 0.0;
        for (size_t k = 0; k < s.joints.size(); ++k) {
          d = std::max(d, std::abs(std::remainder(s.joints[k] - planted[t][k], 2 * std::numbers::pi)));
        }
        hit = hit || d < 1e-6;
      }
      found += hit;
      if (!hit) missed.push_back(fmt::format("target {}: {} solutions, {} unresolved clusters, {}", t,
                                             one[t]->solutions.size(), one[t]->unresolved_clusters,
                                             one[t]->complete ? "complete" : "incomplete"));
    }
    // The whole pipeline per target (formulation, the planner's race, the search).
    const int pipeline_targets = std::min(count, 50);
    std::vector<double> pipeline;
    for (int t = 0; t < pipeline_targets; ++t) {
      Problem p;
      p.chain = arm;
      p.chain.target = targets[static_cast<size_t>(t)];
      t0 = std::chrono::steady_clock::now();
      (void)SolveMechanism(p, p.solver);
      pipeline.push_back(Seconds(t0));
    }
    std::sort(pipeline.begin(), pipeline.end());
    const double pipeline_s = pipeline[pipeline.size() / 2];
    fmt::print("{:<18} {:>9.1f} {:>10.1f} {:>10.1f} {:>6.2f}x {:>10.1f} {:>10.1f} {:>8.2f} {:>8.1f} {:>9} {:>5}  {}\n",
               name, build_s * 1e3, one_s / count * 1e6, two_s / count * 1e6, one_s / two_s, median_s * 1e6,
               pipeline_s * 1e6,
               static_cast<double>(solutions) / count, solutions ? 100.0 * certified / solutions : 0.0,
               fmt::format("{}/{}", found, count), unresolved, solver->plan());
    for (const std::string& m : missed) fmt::print("    planted values not found: {}\n", m);
  }
  return 0;
}
