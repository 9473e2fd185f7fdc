// The `constraint` command-line program: solve a mechanism file and report.
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "constraint/asmt/asmt_reader.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/io/reader_registry.h"
#include "constraint/io/result_file.h"
#include "constraint/lp/lp_pruner.h"
#include "constraint/search/pruner_registry.h"
#include "constraint/pipeline/solve_mechanism.h"
#ifdef CONSTRAINT_HAVE_STEP
#include "constraint/step/step_reader.h"
#endif
#include "ik_command.h"
#include "joint_plot.h"
#include "joint_plot_options.h"
#include "output_path.h"
#include "plot_command.h"
#include "plot_data.h"

namespace {

using namespace constraint;
using cli::CheckWritable;

struct SolveArgs {
  std::string file;
  std::string json_out;
  std::string plot_out;
  std::optional<double> sigma;
  std::optional<double> rho;
  int threads = 1;
  std::optional<std::int64_t> max_boxes;
  std::string max_memory;
  std::optional<double> time_limit;
  std::optional<bool> redundant;
  bool redundant_loops = false;
  std::string cyclic;
  std::string strategy;
  std::vector<std::string> eliminate;
  bool quiet = false;
  bool verify_along = false;
  std::string pruner = "trapezoid";
  std::string filter;
  bool skip_unsupported = false;  // .asmt: leave out joints that are not lower pairs
  bool free_motions = false;      // .asmt: do not drive the joints the file's motions drive
  bool motion_set = false;        // an assembly that moves: its whole motion set
  std::string joints;             // STEP: the joints side file
};

std::string Degrees(double radians) { return fmt::format("{:10.5f}", radians * 180 / std::numbers::pi); }

bool IsAngle(const SolveReport& r, size_t i) {
  return i < r.variable_kinds.size() && r.variable_kinds[i] == VariableKind::kAngle;
}

std::string JointValue(const std::string& name, double value, bool angle) {
  return angle ? fmt::format("{}={:.6f} ({:.3f}°)", name, value, value * 180 / std::numbers::pi)
               : fmt::format("{}={:.6f}", name, value);
}

void PrintAssemblyHeader(const AssemblyReport& a) {
  const MobilityReport& m = a.mobility;
  fmt::print("Assembly: {} bodies ({} after merging the fixed ones), {} joints, {} independent "
             "loop{}{}\n",
             a.bodies.size(), m.bodies, m.joints, m.loops, m.loops == 1 ? "" : "s",
             m.redundant_loops > 0 ? fmt::format(" (+{} redundant)", m.redundant_loops) : "");
  for (size_t l = 0; l < a.loops.size(); ++l) {
    fmt::print("  loop {}{}: {}\n", l + 1, static_cast<int>(l) >= a.independent_loops ? " (redundant)" : "",
               fmt::join(a.loops[l], " → "));
  }
  std::vector<std::string> fixed;
  for (const JointVariableInfo& v : a.joint_variables) {
    if (v.role == VariableRole::kDriven) fixed.push_back(fmt::format("{}={:g}", v.name, v.value));
  }
  if (!fixed.empty()) fmt::print("Driven: {}\n", fmt::join(fixed, ", "));
}

void PrintMobility(const AssemblyReport& a) {
  const MobilityReport& m = a.mobility;
  fmt::print("\nMobility: Grübler–Kutzbach count {} (6·({} − parts) − Σ(6 − f) over {} joints "
             "with {} freedoms){}; found: {}\n",
             m.grubler, m.bodies, m.joints, m.joint_freedoms,
             m.driven > 0 ? fmt::format(", {} with {} driven", m.grubler - m.driven, m.driven) : "",
             m.found < 0 ? "no assembly" : fmt::format("{} degree{} of freedom", m.found, m.found == 1 ? "" : "s"));
  fmt::print("  {}\n", m.verdict);
}

void PrintConfigurations(const SolveReport& r) {
  const AssemblyReport& a = *r.assembly;
  const SolutionSet& set = r.solutions;
  size_t width = 4;
  for (const std::string& b : a.bodies) width = std::max(width, b.size());
  for (size_t s = 0; s < set.solutions.size() && s < a.configurations.size(); ++s) {
    const Solution& sol = set.solutions[s];
    const AssemblyConfiguration& c = a.configurations[s];
    fmt::print("{:>4}  {:<9}  residual {:.1e}{}\n", s + 1, sol.certified ? "certified" : "unproven",
               sol.residual,
               c.distance >= 0 ? fmt::format("  distance to the file's placement {:.3g}{}",
                                             c.distance, s == 0 ? " (nearest)" : "")
                               : "");
    std::vector<std::string> joints;
    for (size_t i = 0; i < c.joint_values.size(); ++i) {
      const JointVariableInfo& v = a.joint_variables[i];
      joints.push_back(JointValue(v.name, c.joint_values[i], v.kind == VariableKind::kAngle));
    }
    for (size_t i = 0; i < joints.size(); i += 3) {
      std::vector<std::string> row(joints.begin() + static_cast<std::ptrdiff_t>(i),
                                   joints.begin() + static_cast<std::ptrdiff_t>(std::min(i + 3, joints.size())));
      fmt::print("      {}\n", fmt::join(row, "   "));
    }
    for (size_t b = 0; b < c.poses.size(); ++b) {
      const Eigen::Matrix4d& p = c.poses[b];
      Eigen::Quaterniond q(Eigen::Matrix3d(p.topLeftCorner<3, 3>()));
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      fmt::print("      {:<{}}  position ({:10.6f}, {:10.6f}, {:10.6f})  quaternion ({:9.6f}, "
                 "{:9.6f}, {:9.6f}, {:9.6f})\n",
                 a.bodies[b], width, p(0, 3), p(1, 3), p(2, 3), q.w(), q.x(), q.y(), q.z());
    }
  }
  fmt::print("(angles in radians with degrees in brackets, lengths in length units; poses in "
             "the world frame, quaternion (w, x, y, z); residual: 4x4 closure error)\n");
}

// The motion set's dimension, its largest components and its singular points.
void PrintMotionSet(const SolveReport& r) {
  const SolutionSet& set = r.solutions;
  int verified = 0;
  for (const JointBox& b : set.boxes) verified += b.verified;
  fmt::print("\nThe solution set is a motion set of dimension {} (estimated): {} boxes in {} "
             "components, {} verified (see --json for the boxes).\n",
             set.dimension, set.boxes.size(), set.components.size(), verified);
  std::vector<size_t> order(set.components.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return set.components[a].boxes > set.components[b].boxes;
  });
  const size_t shown = std::min<size_t>(order.size(), 8);
  for (size_t k = 0; k < shown; ++k) {
    const Component& c = set.components[order[k]];
    fmt::print("  component {:>4}: dimension {:>2}, {:>7} boxes, {:5.1f}% verified, {} certified\n",
               order[k], c.dimension, c.boxes, 100.0 * c.verified / c.boxes, c.certified);
  }
  if (shown < order.size()) fmt::print("  ... and {} smaller components\n", order.size() - shown);
  if (!r.singular_points.empty()) {
    fmt::print("\n{} singular point{} (the Jacobian's rank drops: nodes or transitions):\n",
               r.singular_points.size(), r.singular_points.size() == 1 ? "" : "s");
    for (size_t k = 0; k < r.singular_points.size(); ++k) {
      const SingularPoint& p = r.singular_points[k];
      std::string line = fmt::format("{:>4}  rank {}", k + 1, p.rank);
      for (size_t i = 0; i < p.values.size(); ++i) {
        line += "  " + JointValue(r.variables[i], p.values[i], IsAngle(r, i));
      }
      fmt::print("{}\n", line);
    }
  }
}

// The isolated solutions: configurations with poses for an assembly, else a table.
void PrintSolutions(const SolveReport& r) {
  const SolutionSet& set = r.solutions;
  if (r.assembly) {
    PrintConfigurations(r);
    return;
  }
  std::string header = fmt::format("{:>4}  {:<9}", "#", "status");
  for (const auto& v : r.variables) header += fmt::format(" {:>10}", v);
  header += "   residual";
  fmt::print("{}\n", header);
  int index = 1;
  for (const Solution& s : set.solutions) {
    std::string rad = fmt::format("{:>4}  {:<9}", index++, s.certified ? "certified" : "unproven");
    std::string deg = fmt::format("{:>4}  {:<9}", "", "  [deg]");
    for (size_t i = 0; i < s.values.size(); ++i) {
      rad += fmt::format(" {:10.6f}", s.values[i]);
      deg += IsAngle(r, i) ? " " + Degrees(s.values[i]) : fmt::format(" {:>10}", "");
    }
    rad += fmt::format("   {:.1e}", s.residual);
    fmt::print("{}\n{}\n", rad, deg);
  }
  fmt::print("(values in radians and length units; [deg] rows give the angles in degrees; "
             "residual: 4x4 closure error)\n");
  if (set.unresolved_clusters > 0) {
    fmt::print("{} cluster(s) of solution boxes did not refine to a solution (no root found "
               "there by Newton; see --json for the boxes).\n",
               set.unresolved_clusters);
  }
}

// An assembly solved part by part: each part's modes, then the configuration with each
// part at its nearest mode.
void PrintParts(const SolveReport& r) {
  int loop_parts = 0;
  for (const PartReport& p : r.parts) loop_parts += p.on_loops;
  fmt::print("\n{} independent part{} ({} with loops, {} joints on no loop):\n", r.parts.size(),
             r.parts.size() == 1 ? "" : "s", loop_parts, r.parts.size() - static_cast<size_t>(loop_parts));
  for (size_t k = 0; k < r.parts.size(); ++k) {
    const PartReport& p = r.parts[k];
    if (!p.on_loops && r.parts.size() > 12) continue;  // many free joints: see --json
    int certified = 0;
    for (const PartReport::Mode& mode : p.modes) certified += mode.certified;
    fmt::print("  part {:>3}: {}; dimension {}; {} mode{} ({} certified){}\n", k + 1,
               fmt::join(p.joints, ", "), p.dimension, p.modes.size(), p.modes.size() == 1 ? "" : "s",
               certified, p.complete() ? "" : " INCOMPLETE");
    fmt::print("            {}\n", p.message);
    // A loop part's modes, nearest first (the joints on no loop show in the configuration).
    constexpr size_t kShownModes = 8;
    for (size_t i = 0; p.on_loops && i < p.modes.size() && i < kShownModes; ++i) {
      const PartReport::Mode& mode = p.modes[i];
      std::vector<std::string> values;
      for (size_t v = 0; v < mode.values.size(); ++v) {
        values.push_back(fmt::format("{}={:.6f}", p.variables[v], mode.values[v]));
      }
      fmt::print("    mode {:>2}  {:<9}  distance {:.3g}   {}\n", i + 1,
                 mode.certified ? "certified" : "unproven", mode.distance, fmt::join(values, "  "));
    }
    if (p.on_loops && p.modes.size() > kShownModes) {
      fmt::print("    ... and {} more (see --json)\n", p.modes.size() - kShownModes);
    }
  }
  const SolutionSet& set = r.solutions;
  if (set.dimension < 0 || set.solutions.empty()) {
    fmt::print("\nThe assembly does not assemble{}: see the parts above.\n",
               r.summary.complete() ? " (proven)" : " in the searched part");
    return;
  }
  fmt::print("\nThe configuration nearest the placement (each part at its nearest mode; "
             "{} degree{} of freedom held):\n",
             set.dimension, set.dimension == 1 ? "" : "s");
  PrintConfigurations(r);
}

void PrintReport(const SolveReport& r, const Problem& m) {
  const SolutionSet& set = r.solutions;
  fmt::print("Mechanism: {}{}\n", m.path, r.name.empty() ? "" : " (" + r.name + ")");
  if (r.assembly) {
    PrintAssemblyHeader(*r.assembly);
    fmt::print("Unknowns: {}, sigma = {:g}, rho = {:g}\n", fmt::join(r.variables, ", "), r.sigma,
               r.rho);
  } else {
    fmt::print("Variables: {} ({} links), sigma = {:g}, rho = {:g}\n", fmt::join(r.variables, ", "),
               m.chain.links.size(), r.sigma, r.rho);
  }
  if (r.assembly) {
    for (const std::string& w : r.assembly->warnings) fmt::print("Note: {}\n", w);
    PrintMobility(*r.assembly);
  }
  if (!r.summary.complete()) {
    fmt::print("WARNING: the search is incomplete ({}); solutions may be missing.\n",
               r.summary.BriefReport());
  }
  if (!r.parts.empty()) {
    PrintParts(r);
  } else if (set.dimension < 0) {
    fmt::print("\nNo solution exists{}.\n", r.summary.complete() ? " (the whole domain was searched)" : " in the searched part");
  } else if (set.dimension > 0) {
    PrintMotionSet(r);
    if (!set.solutions.empty()) {
      fmt::print("\nBeside the motion set, {} isolated solution{} ({} certified):\n",
                 set.solutions.size(), set.solutions.size() == 1 ? "" : "s", set.certified());
      PrintSolutions(r);
    }
  } else if (set.solutions.empty()) {
    fmt::print("\nNo solution was found in the {} solution boxes: Newton's method converged to "
               "no root within the joint ranges in any of their {} components. They may hold "
               "roots too ill-conditioned to refine, or none (the boxes only could not be "
               "excluded at this sigma; a table rounded to few digits often leaves such "
               "near-solutions).\n",
               set.boxes.size(), set.components.size());
  } else {
    fmt::print("\n{} {}{} ({} certified):\n", set.solutions.size(),
               r.assembly ? "configuration" : "solution", set.solutions.size() == 1 ? "" : "s",
               set.certified());
    PrintSolutions(r);
  }
  if (r.strategy == "auto") {
    fmt::print("\nStrategy (planner): {}; the race took {:.6f} s\n", r.strategy_reason,
               r.planner_time_s);
    for (const std::string& why : r.planner_rejected) fmt::print("  not eliminated: {}\n", why);
  }
  if (r.two_phase()) {
    fmt::print("\nPhase 1: the reduced system, {}\n{}",
               r.eliminated.empty() ? std::string("pairs eliminated from cyclic permutations")
                                    : fmt::format("{} eliminated", fmt::join(r.eliminated, ", ")),
               r.reduced_summary.FullReport());
    fmt::print("\nPhase 2: the full system on phase 1's solution boxes");
  }
  fmt::print("\nPruner: {}\n{}", r.pruner, r.summary.FullReport());
  if (!r.filter.empty()) {
    fmt::print("\nFilter of the solution boxes: {}\n{}", r.filter, r.filter_summary.FullReport());
  }
  fmt::print("Components         {:>12}\n", set.components.size());
  fmt::print("Total time [s]     {:>12.6f}   (with formulation, refinement and certification)\n",
             r.total_time_s);
}

// `solve --plot OUT`: the result as `constraint plot` would draw it, with its defaults.
int PlotReport(const SolveReport& report, const SolveArgs& args) {
  const std::string& out = args.plot_out;
  StatusOr<cli::PlotData> data = cli::ParsePlotData(
      ResultJson(report), report.name.empty() ? report.mechanism_path : report.name);
  if (!data.ok()) {
    fmt::print(stderr, "constraint: internal error: {}\n", data.status().message());
    return 4;
  }
  if (data->boxes.empty() && data->solutions.empty()) {
    if (!args.quiet) fmt::print(stderr, "constraint: warning: {}: not written: no solution to plot\n", out);
    return 0;
  }
  cli::JointPlotOptions options;
  options.out = out;
  const Status drawn = cli::DrawJointPlot(*data, options);
  if (!drawn.ok()) {
    fmt::print(stderr, "constraint: {}\n", drawn.message());
    return 3;
  }
  return 0;
}

// `--max-memory`: a whole number of bytes, or of KiB, MiB or GiB with the suffix K, M or
// G; nullopt if it is not one (or would overflow).
std::optional<std::int64_t> ParseByteCount(const std::string& text) {
  size_t digits = 0;
  while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') ++digits;
  if (digits == 0 || digits > 18) return std::nullopt;
  std::int64_t value = std::stoll(text.substr(0, digits));
  const std::string suffix = text.substr(digits);
  int shift = 0;
  if (suffix == "K" || suffix == "k") {
    shift = 10;
  } else if (suffix == "M" || suffix == "m") {
    shift = 20;
  } else if (suffix == "G" || suffix == "g") {
    shift = 30;
  } else if (!suffix.empty()) {
    return std::nullopt;
  }
  if (value > (std::numeric_limits<std::int64_t>::max() >> shift)) return std::nullopt;
  return value << shift;
}

// The formats `constraint solve` reads, by extension: mechanism JSON, .asmt and, when
// the STEP plugin is built, STEP (otherwise a .step file is refused with the reason).
ReaderRegistry Readers() {
  ReaderRegistry readers;
  RegisterBuiltinReaders(&readers);
  RegisterAsmtReader(&readers);
#ifdef CONSTRAINT_HAVE_STEP
  step::RegisterStepReader(&readers);
#else
  readers.RegisterUnavailable("STEP", {".step", ".stp"},
                              "the STEP plugin (plugins/step) was not built: it needs OpenCASCADE "
                              "(scripts/deps.sh) and CONSTRAINT_WITH_OCCT=ON");
#endif
  return readers;
}

// The file through the reader its extension selects; "-" reads a mechanism file from
// stdin.
StatusOr<Problem> ReadInput(const SolveArgs& args, const ReaderRegistry& readers) {
  if (args.file == "-") {
    if (!args.joints.empty()) {
      return Status::Error("<stdin>: a joints file (" + args.joints +
                           ") was given, but a mechanism JSON file holds its own joints");
    }
    const std::string text{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
    return ParseMechanism(text, "<stdin>");
  }
  ReadOptions options;
  options.skip_unsupported_joints = args.skip_unsupported;
  options.apply_motions = !args.free_motions;
  options.joints_path = args.joints;
  return readers.Read(args.file, options);
}

int RunSolve(const SolveArgs& args, const ReaderRegistry& readers) {
  StatusOr<Problem> mechanism = ReadInput(args, readers);
  if (!mechanism.ok()) {
    fmt::print(stderr, "constraint: {}\n", mechanism.status().message());
    return 2;
  }
  Problem m = std::move(mechanism).value();
  if (args.motion_set) m.motion_set = true;
  SolverOptions options = m.solver;
  // The command line's values are checked here, so that a message names the option as
  // typed (SolverOptions::IsValid names its fields).
  if (args.sigma && !(std::isfinite(*args.sigma) && *args.sigma > 0.0)) {
    fmt::print(stderr, "constraint: --sigma: expected a finite number > 0, got {}\n", *args.sigma);
    return 2;
  }
  if (args.rho && !(std::isfinite(*args.rho) && *args.rho > 0.0 && *args.rho < 1.0)) {
    fmt::print(stderr, "constraint: --rho: expected a number in (0, 1), got {}\n", *args.rho);
    return 2;
  }
  if (args.max_boxes && *args.max_boxes < 0) {
    fmt::print(stderr, "constraint: --max-boxes: expected a whole number >= 0 (0: no limit), got {}\n",
               *args.max_boxes);
    return 2;
  }
  if (args.time_limit && !(std::isfinite(*args.time_limit) && *args.time_limit >= 0.0)) {
    fmt::print(stderr, "constraint: --time-limit: expected a number of seconds >= 0 (0: no limit), got {}\n",
               *args.time_limit);
    return 2;
  }
  if (args.sigma) options.sigma = *args.sigma;
  if (args.rho) options.rho = *args.rho;
  if (args.max_boxes) options.max_boxes = *args.max_boxes;
  if (args.time_limit) options.time_limit_s = *args.time_limit;
  if (args.redundant) {
    m.formulation.redundant_equation = *args.redundant;
    m.assembly_formulation.redundant_equation = *args.redundant;
  }
  if (args.redundant_loops) m.assembly_formulation.redundant_loops = true;
  if (!args.eliminate.empty()) m.eliminate = args.eliminate;
  if (!args.strategy.empty()) m.strategy = args.strategy;
  if (!args.cyclic.empty()) {
    const std::optional<CyclicPermutations> mode = ParseCyclicPermutations(args.cyclic);
    if (!mode) {
      fmt::print(stderr, "constraint: --cyclic: expected none, variables or all, got '{}'\n",
                 args.cyclic);
      return 2;
    }
    m.formulation.cyclic_permutations = *mode;
    m.assembly_formulation.cyclic_permutations = *mode;
  }
  // Checked here too, so that the message names the option as typed.
  if (args.threads < 1 || args.threads > SolverOptions::kMaxThreads) {
    fmt::print(stderr, "constraint: --threads: expected a whole number in [1, {}], got {}\n",
               SolverOptions::kMaxThreads, args.threads);
    return 2;
  }
  options.threads = args.threads;
  if (!args.max_memory.empty()) {
    const std::optional<std::int64_t> bytes = ParseByteCount(args.max_memory);
    if (!bytes) {
      fmt::print(stderr, "constraint: --max-memory: expected a whole number of bytes, optionally "
                         "with K, M or G (0: no limit), got '{}'\n",
                 args.max_memory);
      return 2;
    }
    options.max_memory_bytes = *bytes;
  }
  if (args.verify_along) options.verify_along_solution_set = true;
  std::string why;
  if (!options.IsValid(&why)) {
    fmt::print(stderr, "constraint: {}\n", why);
    return 2;
  }
  const bool json_to_stdout = args.json_out == "-";
  if (!args.json_out.empty() && !json_to_stdout) {
    if (const std::string bad = CheckWritable(args.json_out, "result file"); !bad.empty()) {
      fmt::print(stderr, "constraint: {}\n", bad);
      return 2;
    }
  }
  if (!args.plot_out.empty()) {
    std::string bad;
    if (StatusOr<cli::PlotFormat> format = cli::PlotFormatFor(args.plot_out); !format.ok()) {
      bad = "--plot: " + format.status().message();
    } else {
      bad = CheckWritable(args.plot_out, "plot");
    }
    if (!bad.empty()) {
      fmt::print(stderr, "constraint: {}\n", bad);
      return 2;
    }
  }

  PrunerRegistry registry;
  RegisterBuiltinPruners(&registry);
  RegisterLpPruner(&registry);
  StatusOr<std::unique_ptr<Pruner>> pruner = registry.Create(args.pruner);
  if (!pruner.ok()) {
    fmt::print(stderr, "constraint: --pruner: {}\n", pruner.status().message());
    return 2;
  }
  std::unique_ptr<Pruner> filter;
  if (!args.filter.empty()) {
    StatusOr<std::unique_ptr<Pruner>> made = registry.Create(args.filter);
    if (!made.ok()) {
      fmt::print(stderr, "constraint: --filter: {}\n", made.status().message());
      return 2;
    }
    filter = std::move(made).value();
  }
  if (!args.quiet) {
    for (const std::string& w : m.warnings) fmt::print(stderr, "constraint: warning: {}\n", w);
  }
  const bool tty = isatty(fileno(stderr)) && !args.quiet;
  if (tty) {
    options.progress = [](double share) {
      fmt::print(stderr, "\r  searching: {:5.1f}% of the volume resolved", 100 * share);
      std::fflush(stderr);
    };
  }
  const SolveStrategy strategy{pruner.value().get(), filter.get()};
  StatusOr<SolveReport> report = SolveMechanism(m, options, strategy);
  if (tty) fmt::print(stderr, "\r{:60}\r", "");
  if (!report.ok()) {
    fmt::print(stderr, "constraint: {}\n", report.status().message());
    return 2;
  }
  // With --json -, stdout carries the result file alone: no summary.
  if (!args.quiet && !json_to_stdout) PrintReport(*report, m);
  if (json_to_stdout) {
    fmt::print("{}\n", ResultJson(*report));
  } else if (!args.json_out.empty()) {
    const Status written = WriteResultFile(*report, args.json_out);
    if (!written.ok()) {
      fmt::print(stderr, "constraint: {}\n", written.message());
      return 3;
    }
  }
  if (!args.plot_out.empty()) return PlotReport(*report, args);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"libconstraint: every configuration of a mechanism, certified (trapezoid method)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", CONSTRAINT_VERSION_STRING, "Print the version and exit");
  SolveArgs args;
  const ReaderRegistry readers = Readers();
  CLI::App* solve = app.add_subcommand("solve", "Solve a mechanism file and print the solutions");
  solve->add_option("file", args.file,
                    "The model, in the format its extension names: " + readers.FormatList() +
                        "; - reads mechanism JSON (constraint-mechanism/1) from stdin")
      ->required();
  solve->add_option("--sigma", args.sigma,
                    "Resolution: largest side of a solution box, in t = tan(theta/2) and length "
                    "units (default: the file's, else 1e-4)");
  solve->add_option("--rho", args.rho, "Repeat box reduction while the volume shrinks below "
                                       "this ratio (default 0.5)");
  // Range checks are SolverOptions::IsValid's, so that their messages name the bound
  // (--threads is checked again where it is applied, to name the option).
  solve->add_option("--threads", args.threads,
                    "Worker threads, 1 to 1024 (parallel branch and prune on oneTBB; default 1)");
  solve->add_option("--max-boxes", args.max_boxes, "Stop after this many processed boxes (the "
                                                   "result is then marked incomplete; 0: no limit)");
  solve->add_option("--max-memory", args.max_memory,
                    "Stop (incomplete) before the search's boxes take more than this many bytes; "
                    "K, M or G for KiB, MiB or GiB (default: the file's, else 1G; 0: no limit)");
  solve->add_option("--time-limit", args.time_limit,
                    "Stop the search (incomplete) after this many seconds; formulation and "
                    "analysis come on top (default: the file's, else no limit; 0: no limit)");
  solve->add_flag_callback(
      "--redundant", [&args] { args.redundant = true; },
      "Use the seventh, redundant epsilon closure equation per loop (thesis 5.1; the default "
      "unless the file's options say otherwise)");
  solve->add_flag_callback(
      "--no-redundant", [&args] { args.redundant = false; },
      "Only the six independent closure equations per loop (the thesis's basic formulation)");
  solve->add_option("--eliminate", args.eliminate,
                    "Eliminate these variables (consecutive around one loop, e.g. "
                    "theta1,theta6), then search in two phases (thesis 6.1)")
      ->delimiter(',');
  solve->add_option("--strategy", args.strategy,
                    "auto (default): the planner chooses what to eliminate, racing the "
                    "candidates against the plain system; plain: no elimination")
      ->check(CLI::IsMember({"auto", "plain"}));
  solve->add_flag("--redundant-loops", args.redundant_loops,
                  "Assemblies: add the compositions of overlapping loops as redundant loops "
                  "(thesis 5.3)");
  solve->add_option("--cyclic", args.cyclic,
                    "Add cyclic permutations of each loop as redundant equations (thesis 5.2): "
                    "none (default), variables (start at each joint variable) or all");
  solve->add_flag("--verify-along", args.verify_along,
                  "On motion sets, retry the Newton verification of a box from a point moved "
                  "along the set towards its centre (about twice the verified boxes, slower)");
  solve->add_option("--pruner", args.pruner,
                    "Box reduction: trapezoid (default) or lp (thesis 3.2.1, CoinOR Clp)");
  solve->add_option("--filter", args.filter,
                    "Prune the solution boxes again with this pruner (e.g. lp: the thesis's "
                    "hybrid strategy, which removes most of the clustering)");
  solve->add_flag("--skip-unsupported", args.skip_unsupported,
                  ".asmt: leave out joints that are neither lower pairs, chains of them nor "
                  "couplings (cams: CurveCurveContact...), each with a warning, instead of "
                  "refusing the file");
  solve->add_flag("--motion-set", args.motion_set,
                  "an assembly that moves: find its whole motion set instead of every mode at "
                  "the placement with its freedoms held there");
  solve->add_flag("--free-motions", args.free_motions,
                  ".asmt: do not drive the joints the file's motions drive (at its start time)");
  solve->add_option("--joints", args.joints,
                    "STEP: the joints side file (JSON, constraint-step-joints/1): the joints "
                    "between the parts, the fixed parts, ranges and driven values");
  solve->add_option("--json", args.json_out,
                    "Write the result file (JSON) here; - writes it to stdout instead of the summary");
  solve->add_option("--plot", args.plot_out,
                    "Also draw the result as `constraint plot` does (input: the first "
                    "variable, 1200x900) into this .png or .svg file");
  solve->add_flag("-q,--quiet", args.quiet, "Print nothing but errors");

  cli::IkArgs ik_args;
  CLI::App* ik = app.add_subcommand(
      "ik", "Every inverse-kinematics solution of an arm for each of many targets, certified");
  ik->add_option("arm", ik_args.arm, "The arm: a mechanism file with a dh_chain (its own target is ignored)")
      ->required();
  ik->add_option("--targets", ik_args.targets,
                 "The targets (JSON, constraint-targets/1): 4x4 poses or {position, quaternion}")
      ->required();
  ik->add_option("--threads", ik_args.threads, "Targets solved at once, 1 to 1024 (oneTBB; default 1)");
  ik->add_option("--json", ik_args.json_out,
                 "Write the results (JSON, constraint-ik-result/1) here; - writes them to stdout");
  ik->add_flag("-q,--quiet", ik_args.quiet, "Print nothing but errors");

  cli::PlotArgs plot_args;
  CLI::App* plot = app.add_subcommand(
      "plot", "Draw a result file's input-output relations: every joint against an input "
              "joint, one panel per joint, components in distinct colours (PNG or SVG)");
  plot->add_option("result", plot_args.result, "Result file (JSON, from constraint solve --json)")
      ->required();
  plot->add_option("--input", plot_args.input,
                   "Variable on the x axis of every panel (default: the first variable)");
  plot->add_option("-o,--out", plot_args.out,
                   "Image file; .png (cairo PNG) or .svg (cairo SVG) by its extension "
                   "(default: RESULT with the extension .png)");
  plot->add_option("--size", plot_args.size,
                   "Image size WIDTHxHEIGHT in pixels (SVG: points), default 1200x900");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    // `constraint --help` describes the subcommands' options too.
    if (!app.got_subcommand(solve) && !app.got_subcommand(plot) && !app.got_subcommand(ik)) {
      fmt::print("{}", app.help("", CLI::AppFormatMode::All));
      return 0;
    }
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad input: one line on stderr and status 2, as for a bad file.
    std::string what = e.what();
    for (char& c : what) c = c == '\n' ? ' ' : c;
    fmt::print(stderr, "constraint: {} (see --help)\n", what);
    return 2;
  }
  try {
    if (app.got_subcommand(ik)) return cli::RunIk(ik_args);
    return app.got_subcommand(plot) ? cli::RunPlot(plot_args) : RunSolve(args, readers);
  } catch (const std::exception& e) {
    fmt::print(stderr, "constraint: internal error: {}\n", e.what());
    return 4;
  }
}
