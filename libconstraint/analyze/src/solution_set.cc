#include "constraint/analyze/solution_set.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "constraint/analyze/box_clusters.h"
#include "constraint/analyze/certification.h"
#include "constraint/system/angle_chart.h"

#ifdef CONSTRAINT_HAVE_TBB
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace constraint {
namespace {

AngleChart ChartOf(Monomial far_charts, int i) {
  return (far_charts >> i) & 1 ? AngleChart::kFar : AngleChart::kNear;
}

bool SameSolution(const EquationSystem& system, const std::vector<double>& a,
                  const std::vector<double>& b, double tolerance) {
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    if (v.kind == VariableKind::kAngle) {
      if (std::abs(WrapAngle(a[i] - b[i])) > tolerance * (1 + std::abs(a[i]))) return false;
    } else if (std::abs(a[i] - b[i]) > tolerance * (v.scale + std::abs(a[i]))) {
      return false;
    }
  }
  return true;
}

bool InRanges(const EquationSystem& system, const std::vector<double>& values) {
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    if (v.kind == VariableKind::kAngle) {
      const double slack = 1e-9 * (1 + std::abs(values[i]));
      if (v.range.width() >= 2 * std::numbers::pi) continue;
      // Distance past lo, modulo one turn, must be within the width.
      double past = std::fmod(values[i] - v.range.lo, 2 * std::numbers::pi);
      if (past < 0) past += 2 * std::numbers::pi;
      if (past > v.range.width() + slack && 2 * std::numbers::pi - past > slack) return false;
    } else {
      const double slack = 1e-9 * (v.scale + std::abs(values[i]));
      if (values[i] < v.range.lo - slack || values[i] > v.range.hi + slack) return false;
    }
  }
  return true;
}

}  // namespace

int SolutionSet::certified() const {
  return static_cast<int>(std::count_if(solutions.begin(), solutions.end(),
                                        [](const Solution& s) { return s.certified; }));
}

std::vector<double> JointValues(const EquationSystem& system, Monomial far_charts,
                                std::span<const double> x) {
  std::vector<double> values(x.begin(), x.end());
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    values[i] = v.kind == VariableKind::kAngle ? AngleFromChart(ChartOf(far_charts, i), x[i])
                                               : v.scale * x[i];
  }
  return values;
}

std::vector<double> SearchCoordinates(const EquationSystem& system,
                                      std::span<const double> values, Monomial* far_charts) {
  std::vector<double> x(values.begin(), values.end());
  *far_charts = 0;
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    if (v.kind != VariableKind::kAngle) {
      x[i] = values[i] / v.scale;
      continue;
    }
    const double q = WrapAngle(values[i]);
    if (std::abs(q) <= std::numbers::pi / 2) {
      x[i] = std::tan(q / 2);
    } else {
      *far_charts |= Monomial{1} << i;
      x[i] = std::tan(WrapAngle(q - std::numbers::pi) / 2);
    }
  }
  return x;
}

JointBox ToJointBox(const EquationSystem& system, const Box& box) {
  JointBox out{box.lo, box.hi, false, false};
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    if (v.kind != VariableKind::kAngle) {
      out.lo[i] = v.scale * box.lo[i];
      out.hi[i] = v.scale * box.hi[i];
      continue;
    }
    double lo = UnwrappedAngleFromChart(ChartOf(box.far_charts, i), box.lo[i]);
    double hi = UnwrappedAngleFromChart(ChartOf(box.far_charts, i), box.hi[i]);
    if (lo > std::numbers::pi) {  // wholly past π: shift into (-π, π]
      lo -= 2 * std::numbers::pi;
      hi -= 2 * std::numbers::pi;
    }
    out.lo[i] = lo;
    out.hi[i] = hi;
  }
  return out;
}

SolutionSet AnalyzeSolutions(const EquationSystem& system, const SearchResult& search,
                             const AnalysisOptions& options) {
  SolutionSet set;
  const int n = system.num_variables();
  for (const SolutionBox& b : search.solution_boxes) {
    JointBox joint = ToJointBox(system, b.box);
    joint.verified = b.verified;
    joint.certified = b.miranda || b.unique_root;
    set.boxes.push_back(std::move(joint));
  }
  if (search.solution_boxes.empty()) return set;

  // Components: boxes that touch, within a chart or across the charts' common edges.
  std::vector<Box> boxes;
  double widest = 0.0;
  for (const SolutionBox& b : search.solution_boxes) {
    boxes.push_back(b.box);
    widest = std::max(widest, b.box.MaxWidth());
  }
  // Touching boxes share a face exactly (a root on it survives in both); the tolerance
  // only absorbs the outward rounding of clipping.
  const std::vector<std::vector<int>> clusters =
      TouchingClustersAcrossCharts(boxes, system.angle_variables(), 1e-9 * (1 + widest), options.threads);
  set.clusters = static_cast<int>(clusters.size());
  for (const std::vector<int>& cluster : clusters) {
    Component c;
    std::vector<int> ranks;
    c.bounds = set.boxes[cluster[0]];
    for (int index : cluster) {
      JointBox& b = set.boxes[index];
      b.component = static_cast<int>(set.components.size());
      ++c.boxes;
      c.verified += b.verified;
      c.certified += b.certified;
      for (int i = 0; i < n; ++i) {
        c.bounds.lo[i] = std::min(c.bounds.lo[i], b.lo[i]);
        c.bounds.hi[i] = std::max(c.bounds.hi[i], b.hi[i]);
      }
      if (search.solution_boxes[index].refined) ranks.push_back(search.solution_boxes[index].jacobian_rank);
    }
    c.bounds.verified = c.bounds.certified = false;
    c.bounds.component = static_cast<int>(set.components.size());
    if (!ranks.empty()) {
      std::nth_element(ranks.begin(), ranks.begin() + ranks.size() / 2, ranks.end());
      c.dimension = n - ranks[ranks.size() / 2];
    }
    set.components.push_back(std::move(c));
  }

  // The dimension of the set: the median over every refined point, so that the few
  // singular points of a curve (where the rank drops) do not raise it.
  std::vector<int> ranks;
  for (const SolutionBox& b : search.solution_boxes) {
    if (b.refined) ranks.push_back(b.jacobian_rank);
  }
  if (ranks.empty()) {  // Newton converged nowhere: what the equation count suggests
    set.dimension = std::max(0, n - system.num_certified_equations());
  } else {
    std::nth_element(ranks.begin(), ranks.begin() + ranks.size() / 2, ranks.end());
    set.dimension = n - ranks[ranks.size() / 2];
  }

  struct Refined {
    std::vector<double> x;
    Monomial far_charts;
    std::vector<double> values;
    double residual;
    int boxes;
    const Box* proof;  // the box in which the search proved this one root (unique_root)
  };
  // Isolated solutions are listed whatever the rest of the set is: each cluster is
  // judged by its own dimension, so neither a curve beside them nor one singular root
  // hides the regular roots.
  std::vector<Refined> distinct;
  for (size_t k = 0; k < clusters.size(); ++k) {
    const std::vector<int>& cluster = clusters[k];
    bool found = false;
    for (int index : cluster) {
      const SolutionBox& b = search.solution_boxes[index];
      if (!b.refined) continue;
      found = true;
      if (set.components[k].dimension > 0) continue;  // a motion: its points are not solutions
      Refined r{b.refined_point, b.box.far_charts,
                JointValues(system, b.box.far_charts, b.refined_point), b.refined_residual, 1,
                b.unique_root ? &b.box : nullptr};
      if (!InRanges(system, r.values)) continue;
      auto same = std::find_if(distinct.begin(), distinct.end(), [&](const Refined& d) {
        return SameSolution(system, d.values, r.values, options.duplicate_tolerance);
      });
      if (same == distinct.end()) {
        distinct.push_back(std::move(r));
      } else {
        ++same->boxes;
      }
    }
    set.unresolved_clusters += !found;
  }
  set.solutions.resize(distinct.size());
  auto certify = [&](size_t s) {
    const Refined& r = distinct[s];
    Solution& solution = set.solutions[s];
    solution.values = r.values;
    solution.equation_residual = r.residual;
    solution.boxes = r.boxes;
    // A root the search proved (a phase-2 box settled by Krawczyk's test, in a box as
    // tight as CertifyRoot's) needs no second proof.
    const Certificate certificate = r.proof ? Certificate{.proven = true, .box = *r.proof, .unique = true}
                                            : CertifyRoot(system, r.far_charts, r.x);
    if (certificate.proven) {
      solution.certified_box = ToJointBox(system, certificate.box);
      solution.certified_box.verified = solution.certified_box.certified = true;
      // A root proven in a box that leaves the joint ranges may lie outside them.
      solution.certified = InRanges(system, solution.certified_box.lo) &&
                           InRanges(system, solution.certified_box.hi);
    }
    if (options.closure_residual) solution.residual = options.closure_residual(solution.values);
  };
  // Each certificate is its own (about 0.13 M instructions for a 6R loop's root), so on
  // several threads they are shared out (6r-16's 16: 2.1 M instructions, a sixth of
  // its whole solve).
  bool parallel = options.threads > 1 && distinct.size() > 1;
#ifdef CONSTRAINT_HAVE_TBB
  if (parallel) {
    tbb::task_arena(options.threads).execute([&] {
      tbb::parallel_for(size_t{0}, distinct.size(), [&](size_t s) { certify(s); });
    });
  }
#else
  parallel = false;
#endif
  if (!parallel) {
    for (size_t s = 0; s < distinct.size(); ++s) certify(s);
  }
  std::sort(set.solutions.begin(), set.solutions.end(),
            [](const Solution& a, const Solution& b) { return a.values < b.values; });
  return set;
}

}  // namespace constraint
