// DrawJointPlot on PLplot's C API (plplot.h) and its cairo drivers.
#include "joint_plot.h"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>

namespace constraint::cli {
namespace {

// cmap0 indices. Component rank r is drawn in kFirstComponent + 2 (r mod kPalette.size())
// when verified and in the next index, a lighter tint of it, when not.
constexpr PLINT kBackground = 0;
constexpr PLINT kInk = 1;
constexpr PLINT kGrid = 2;
constexpr PLINT kSolution = 3;
constexpr PLINT kFirstComponent = 4;

// A qualitative palette (Tableau 10); components beyond ten repeat its colours.
constexpr std::array<std::array<PLINT, 3>, 10> kPalette = {{{31, 119, 180},
                                                            {255, 127, 14},
                                                            {44, 160, 44},
                                                            {214, 39, 40},
                                                            {148, 103, 189},
                                                            {140, 86, 75},
                                                            {227, 119, 194},
                                                            {127, 127, 127},
                                                            {188, 189, 34},
                                                            {23, 190, 207}}};
constexpr double kTint = 0.55;  // share of white in the colour of an unverified box
constexpr int kMaxLegendComponents = 10;

const char* const kBoxSymbol = "•";
const char* const kSolutionSymbol = "✕";

PLINT ComponentColour(size_t rank, bool verified) {
  return kFirstComponent + 2 * static_cast<PLINT>(rank % kPalette.size()) + (verified ? 0 : 1);
}

// The value of variable `name` as plotted: degrees wrapped to (−180, 180] for an angle.
double PlotValue(const std::string& name, double value) {
  if (!IsAngleVariable(name)) return value;
  double wrapped = std::remainder(value, 2 * std::numbers::pi);  // in [−π, π]
  if (wrapped <= -std::numbers::pi) wrapped += 2 * std::numbers::pi;
  return wrapped * 180 / std::numbers::pi;
}

struct Axis {
  double lo = 0;
  double hi = 1;
  double major = 0;  // tick spacing; 0 lets PLplot choose
  PLINT minor = 0;
  std::string label;
};

Axis AxisFor(const std::string& name, const std::vector<std::vector<double>>& points,
             size_t index) {
  Axis axis;
  if (IsAngleVariable(name)) {
    axis.lo = -180;
    axis.hi = 180;
    axis.major = 90;
    axis.minor = 3;
    axis.label = name + " [deg]";
    return axis;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const std::vector<double>& p : points) {
    lo = std::min(lo, p[index]);
    hi = std::max(hi, p[index]);
  }
  const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(1.0, 0.1 * std::abs(lo));
  axis.lo = lo - pad;
  axis.hi = hi + pad;
  axis.label = name;
  return axis;
}

// Columns and rows for `panels` panels on a page of aspect `aspect` (width / height):
// cells close to 4:3, few left empty.
std::pair<int, int> ChooseGrid(int panels, double aspect) {
  std::pair<int, int> best{1, panels};
  double best_score = INFINITY;
  for (int cols = 1; cols <= panels; ++cols) {
    const int rows = (panels + cols - 1) / cols;
    const double cell = aspect * rows / cols;
    const double score = std::abs(std::log(cell / (4.0 / 3.0))) + 0.25 * (cols * rows - panels);
    if (score < best_score) {
      best_score = score;
      best = {cols, rows};
    }
  }
  return best;
}

// PLplot's error hooks. plabort (a failed call) is recorded and reported as a Status;
// plexit (fatal) would end the process with several lines on stderr and possibly a
// prompt on stdin, so its handler prints one line, removes the partial file and exits.
std::string g_abort_message;
std::string g_out_path;

void OnPlplotAbort(PLCHAR_VECTOR message) {
  if (g_abort_message.empty()) g_abort_message = message != nullptr ? message : "unknown error";
}

int OnPlplotExit(PLCHAR_VECTOR message) {
  std::fprintf(stderr, "constraint: %s: PLplot failed: %s\n", g_out_path.c_str(),
               message != nullptr ? message : "unknown error");
  std::fflush(stderr);
  std::remove(g_out_path.c_str());
  std::_Exit(4);
}

bool HasDevice(const char* device) {
  std::array<PLCHAR_VECTOR, 128> menu{};
  std::array<PLCHAR_VECTOR, 128> names{};
  PLCHAR_VECTOR* menu_ptr = menu.data();
  PLCHAR_VECTOR* names_ptr = names.data();
  int n = static_cast<int>(names.size());  // in: room in the arrays; out: devices listed
  plgDevs(&menu_ptr, &names_ptr, &n);
  for (int i = 0; i < n; ++i) {
    if (names[i] != nullptr && std::strcmp(names[i], device) == 0) return true;
  }
  return false;
}

// One panel: a variable (y) against the input (x), in plot coordinates.
struct Panel {
  Axis x;
  Axis y;
  // Box centres by (component rank, verified), drawn in this order: the largest component
  // first so that small ones stay visible, each one's verified boxes over its others.
  std::map<std::pair<size_t, bool>, std::pair<std::vector<PLFLT>, std::vector<PLFLT>>> boxes;
  std::vector<PLFLT> solution_x;
  std::vector<PLFLT> solution_y;
};

// Draws `panel` in the viewport [x0, x1] × [y0, y1] (normalized page coordinates).
void DrawPanel(const Panel& panel, double x0, double x1, double y0, double y1, double char_mm) {
  plvpor(x0, x1, y0, y1);
  plwind(panel.x.lo, panel.x.hi, panel.y.lo, panel.y.hi);
  plschr(char_mm, 1.0);
  plcol0(kGrid);
  plwidth(0.5);
  plbox("g", panel.x.major, panel.x.minor, "g", panel.y.major, panel.y.minor);
  plcol0(kInk);
  plwidth(1.0);
  plbox("bcnst", panel.x.major, panel.x.minor, "bcnst", panel.y.major, panel.y.minor);
  plmtex("b", 3.0, 0.5, 0.5, panel.x.label.c_str());
  plmtex("l", 3.4, 0.5, 0.5, panel.y.label.c_str());
  for (const auto& [key, points] : panel.boxes) {
    plcol0(ComponentColour(key.first, key.second));
    plstring(static_cast<PLINT>(points.first.size()), points.first.data(), points.second.data(),
             kBoxSymbol);
  }
  if (!panel.solution_x.empty()) {
    plcol0(kSolution);
    plschr(char_mm, 1.3);
    plstring(static_cast<PLINT>(panel.solution_x.size()), panel.solution_x.data(),
             panel.solution_y.data(), kSolutionSymbol);
    plschr(char_mm, 1.0);
  }
}

struct ComponentInfo {
  int id = 0;
  int boxes = 0;
  int verified = 0;
};

// The key: one entry per component (the largest first, at most kMaxLegendComponents),
// and one for the isolated solutions.
struct Legend {
  std::vector<std::string> texts;
  std::vector<PLINT> colours;
  std::vector<std::string> symbols;

  size_t size() const { return texts.size(); }
  size_t longest() const {
    size_t n = 0;
    for (const std::string& t : texts) n = std::max(n, t.size());
    return n;
  }
};

Legend MakeLegend(const std::vector<ComponentInfo>& components, size_t solutions,
                  int certified_solutions) {
  Legend legend;
  const size_t shown = components.size() > static_cast<size_t>(kMaxLegendComponents)
                           ? kMaxLegendComponents - 1
                           : components.size();
  for (size_t r = 0; r < shown; ++r) {
    const ComponentInfo& c = components[r];
    const std::string label = c.id < 0 ? "no component" : fmt::format("component {}", c.id);
    legend.texts.push_back(fmt::format("{}: {} box{}, {} verified", label, c.boxes,
                                       c.boxes == 1 ? "" : "es", c.verified));
    legend.colours.push_back(ComponentColour(r, true));
    legend.symbols.push_back(kBoxSymbol);
  }
  if (shown < components.size()) {
    int boxes = 0;
    for (size_t r = shown; r < components.size(); ++r) boxes += components[r].boxes;
    legend.texts.push_back(fmt::format("{} more components: {} boxes (colours repeat)",
                                       components.size() - shown, boxes));
    legend.colours.push_back(ComponentColour(shown, true));
    legend.symbols.push_back(kBoxSymbol);
  }
  if (solutions > 0) {
    legend.texts.push_back(fmt::format("{} isolated solution{} ({} certified)", solutions,
                                       solutions == 1 ? "" : "s", certified_solutions));
    legend.colours.push_back(kSolution);
    legend.symbols.push_back(kSolutionSymbol);
  }
  return legend;
}

constexpr double kLegendScale = 0.85;  // legend text, relative to the panels' characters

// Draws `legend` in `rows` × `columns` at the top left of the viewport [x0, x1] × [y0, y1].
void DrawLegend(const Legend& legend, PLINT rows, PLINT columns, double x0, double x1, double y0,
                double y1, double char_mm) {
  const PLINT n = static_cast<PLINT>(legend.size());
  std::vector<PLINT> opts(n, PL_LEGEND_SYMBOL);
  std::vector<PLINT> text_colours(n, kInk);
  std::vector<PLFLT> scales(n, 1.4);
  std::vector<PLINT> numbers(n, 1);
  std::vector<const char*> texts, symbols;
  for (const std::string& t : legend.texts) texts.push_back(t.c_str());
  for (const std::string& s : legend.symbols) symbols.push_back(s.c_str());
  plvpor(x0, x1, y0, y1);
  plwind(0, 1, 0, 1);
  plschr(char_mm, kLegendScale);
  PLFLT width = 0, height = 0;
  pllegend(&width, &height, PL_LEGEND_ROW_MAJOR, PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE,
           0.0, 0.0, 0.02, kBackground, kInk, 1, rows, columns, n, opts.data(), 1.0, 1.0, 2.0,
           0.0, text_colours.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, nullptr,
           nullptr, nullptr, legend.colours.data(), scales.data(), numbers.data(), symbols.data());
}

std::mutex& PlplotMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

bool JointPlotAvailable() { return true; }

Status DrawJointPlot(const PlotData& data, const JointPlotOptions& options) {
  std::string why;
  if (!options.IsValid(data, &why)) return Status::Error(why);
  const PlotFormat format = PlotFormatFor(options.out).value();
  const char* device = format == PlotFormat::kPng ? "pngcairo" : "svgcairo";
  const size_t input = options.InputIndex(data);
  const size_t n = data.variables.size();

  // Plot coordinates of every box centre and every solution.
  std::vector<std::vector<double>> centres, solutions;
  for (const PlotBox& b : data.boxes) {
    std::vector<double> c(n);
    for (size_t i = 0; i < n; ++i) c[i] = PlotValue(data.variables[i], 0.5 * (b.lo[i] + b.hi[i]));
    centres.push_back(std::move(c));
  }
  for (const PlotSolution& s : data.solutions) {
    std::vector<double> c(n);
    for (size_t i = 0; i < n; ++i) c[i] = PlotValue(data.variables[i], s.values[i]);
    solutions.push_back(std::move(c));
  }
  std::vector<std::vector<double>> all = centres;
  all.insert(all.end(), solutions.begin(), solutions.end());

  // Components ranked by size (then id), the largest first: the rank picks the colour,
  // so that the largest ones get distinct colours when there are more than the palette's.
  std::map<int, ComponentInfo> by_id;
  for (const PlotBox& b : data.boxes) {
    ComponentInfo& c = by_id[b.component];
    c.id = b.component;
    ++c.boxes;
    c.verified += b.verified;
  }
  std::vector<ComponentInfo> components;
  for (const auto& [id, info] : by_id) components.push_back(info);
  std::stable_sort(components.begin(), components.end(),
                   [](const ComponentInfo& a, const ComponentInfo& b) { return a.boxes > b.boxes; });
  std::map<int, size_t> rank;
  for (size_t r = 0; r < components.size(); ++r) rank[components[r].id] = r;
  int certified_solutions = 0;
  for (const PlotSolution& s : data.solutions) certified_solutions += s.certified;
  int verified_boxes = 0;
  for (const PlotBox& b : data.boxes) verified_boxes += b.verified;

  std::vector<size_t> outputs;
  for (size_t i = 0; i < n; ++i) {
    if (i != input) outputs.push_back(i);
  }
  if (outputs.empty()) outputs.push_back(input);
  std::vector<Panel> panels;
  const Axis x_axis = AxisFor(data.variables[input], all, input);
  for (size_t out : outputs) {
    Panel panel;
    panel.x = x_axis;
    panel.y = AxisFor(data.variables[out], all, out);
    for (size_t k = 0; k < data.boxes.size(); ++k) {
      auto& points = panel.boxes[{rank[data.boxes[k].component], data.boxes[k].verified}];
      points.first.push_back(centres[k][input]);
      points.second.push_back(centres[k][out]);
    }
    for (const std::vector<double>& s : solutions) {
      panel.solution_x.push_back(s[input]);
      panel.solution_y.push_back(s[out]);
    }
    panels.push_back(std::move(panel));
  }

  std::lock_guard<std::mutex> lock(PlplotMutex());
  if (!HasDevice(device)) {
    return Status::Error(fmt::format("{}: PLplot has no {} driver (install plplot-driver-cairo)",
                                     options.out, device));
  }
  // PLplot would prompt on stdin for another name if it could not open the file itself.
  FILE* file = std::fopen(options.out.c_str(), "wb");
  if (file == nullptr) {
    return Status::Error(options.out + ": cannot write the plot: " + std::strerror(errno));
  }
  g_abort_message.clear();
  g_out_path = options.out;
  plsexit(&OnPlplotExit);
  plsabort(&OnPlplotAbort);
  PLINT previous_stream = 0, stream = 0;
  plgstrm(&previous_stream);
  plmkstrm(&stream);  // a stream of our own: others' settings neither leak in nor out
  plsdev(device);
  plsfile(file);  // PLplot owns it from here and closes it in plend1
  plspage(0, 0, options.width, options.height, 0, 0);
  plscmap0n(kFirstComponent + 2 * static_cast<PLINT>(kPalette.size()));
  plscol0(kBackground, 255, 255, 255);
  plscol0(kInk, 0, 0, 0);
  plscol0(kGrid, 215, 215, 215);
  plscol0(kSolution, 0, 0, 0);
  for (size_t i = 0; i < kPalette.size(); ++i) {
    const auto& [r, g, b] = kPalette[i];
    auto tint = [](PLINT c) { return static_cast<PLINT>(std::lround(c + kTint * (255 - c))); };
    plscol0(ComponentColour(i, true), r, g, b);
    plscol0(ComponentColour(i, false), tint(r), tint(g), tint(b));
  }
  plinit();
  pladv(0);
  plvpor(0, 1, 0, 1);
  PLFLT page_x0 = 0, page_x1 = 0, page_y0 = 0, page_y1 = 0;
  plgspa(&page_x0, &page_x1, &page_y0, &page_y1);  // millimetres
  const double page_w = page_x1 - page_x0, page_h = page_y1 - page_y0;
  // Characters scale with the page, but stay legible (11 pixels) on a small one.
  const double char_mm =
      std::max(std::min(0.015 * page_h, 0.0115 * page_w), 11.0 * page_w / options.width);
  const double cx = char_mm / page_w, cy = char_mm / page_h;  // a character, normalized

  // Title band on top, panels below. The legend goes into the first empty cell of the
  // panel grid, or else into a band at the bottom, in as many columns as fit.
  const Legend legend = MakeLegend(components, solutions.size(), certified_solutions);
  const double legend_char = kLegendScale * char_mm;
  const double entry_mm = legend_char * (0.8 * static_cast<double>(legend.longest()) + 6.0);
  const double title_band = 4.6 * cy;
  const int panel_count = static_cast<int>(panels.size());
  auto [cols, rows] = ChooseGrid(panel_count, page_w / (page_h * (1 - title_band)));
  const double legend_height_mm = (1.9 * static_cast<double>(legend.size()) + 1.0) * legend_char;
  const bool legend_in_cell = legend.size() > 0 && cols * rows > panel_count &&
                              entry_mm <= page_w / cols - 7.2 * char_mm &&
                              legend_height_mm <= page_h * (1 - title_band) / rows - 5.4 * char_mm;
  PLINT legend_columns = 1;
  double legend_band = 0.5 * cy;
  if (legend.size() > 0 && !legend_in_cell) {
    legend_columns = std::clamp<PLINT>(static_cast<PLINT>(0.96 * page_w / entry_mm), 1,
                                       static_cast<PLINT>(legend.size()));
    const PLINT legend_rows = (static_cast<PLINT>(legend.size()) + legend_columns - 1) / legend_columns;
    legend_band = (1.9 * legend_rows + 1.0) * legend_char / page_h;
    std::tie(cols, rows) = ChooseGrid(panel_count, page_w / (page_h * (1 - title_band - legend_band)));
  }
  const double grid_top = 1 - title_band, grid_bottom = legend_band;
  const double cell_w = 1.0 / cols, cell_h = (grid_top - grid_bottom) / rows;
  // Margins in characters: tick labels and the axis label left of and below each panel.
  const double left = 5.2 * cx, right = 2.0 * cx, top = 1.0 * cy, bottom = 4.4 * cy;
  for (int p = 0; p < panel_count; ++p) {
    const int col = p % cols, row = p / cols;
    const double x0 = col * cell_w + left, x1 = (col + 1) * cell_w - right;
    const double y1 = grid_top - row * cell_h - top, y0 = grid_top - (row + 1) * cell_h + bottom;
    if (x1 > x0 && y1 > y0) DrawPanel(panels[p], x0, x1, y0, y1, char_mm);
  }
  if (legend_in_cell) {
    const int col = panel_count % cols, row = panel_count / cols;
    DrawLegend(legend, static_cast<PLINT>(legend.size()), 1, col * cell_w + left,
               (col + 1) * cell_w - right, grid_top - (row + 1) * cell_h + bottom,
               grid_top - row * cell_h - top, char_mm);
  } else if (legend.size() > 0) {
    const PLINT legend_rows = (static_cast<PLINT>(legend.size()) + legend_columns - 1) / legend_columns;
    DrawLegend(legend, legend_rows, legend_columns, 0.02, 0.98, 0.0, legend_band - 0.3 * cy,
               char_mm);
  }

  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(kInk);
  plschr(char_mm, 1.15);
  const std::string name = data.name.empty() ? data.source : data.name;
  plmtex("t", -1.6, 0.5, 0.5,
         fmt::format("{}: input–output relations, input {}", name, data.variables[input]).c_str());
  plschr(char_mm, 0.85);
  std::string subtitle =
      data.dimension >= 0 ? fmt::format("estimated dimension {}", data.dimension) : "";
  if (!data.boxes.empty()) {
    subtitle += fmt::format("{}{} boxes in {} component{}, drawn at their centres ({} verified, "
                            "darker)",
                            subtitle.empty() ? "" : " · ", data.boxes.size(), components.size(),
                            components.size() == 1 ? "" : "s", verified_boxes);
  }
  if (!solutions.empty()) {
    subtitle += fmt::format("{}{} isolated solution{} ({})", subtitle.empty() ? "" : " · ",
                            solutions.size(), solutions.size() == 1 ? "" : "s", kSolutionSymbol);
  }
  plmtex("t", -3.9, 0.5, 0.5, subtitle.c_str());
  plend1();
  plsstrm(previous_stream);
  plsexit(nullptr);
  plsabort(nullptr);

  if (!g_abort_message.empty()) {
    std::remove(options.out.c_str());
    return Status::Error(options.out + ": PLplot failed: " + g_abort_message);
  }
  if (std::FILE* check = std::fopen(options.out.c_str(), "rb"); check == nullptr) {
    return Status::Error(options.out + ": the plot was not written");
  } else {
    const bool empty = std::fgetc(check) == EOF;
    std::fclose(check);
    if (empty) {
      std::remove(options.out.c_str());
      return Status::Error(options.out + ": the plot was not written (empty file)");
    }
  }
  return Status::Ok();
}

}  // namespace constraint::cli
