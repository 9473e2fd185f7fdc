#include "constraint/analyze/certification.h"

#include <bit>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "constraint/search/krawczyk.h"

namespace constraint {
namespace {

constexpr double kUnit = 0x1p-53;  // the unit roundoff of double

}  // namespace

Certificate CertifyRoot(const EquationSystem& system, Monomial far_charts,
                        const std::vector<double>& x) {
  Certificate certificate;
  const int n = system.num_variables();
  if (!system.couplings().empty()) {
    // The couplings are not multi-affine, so G = A F has no extremes at the corners:
    // the Krawczyk test on boxes of growing radius instead (ARCHITECTURE "Couplings").
    if (system.num_certified_equations() != n || static_cast<int>(x.size()) != n) return certificate;
    for (double radius = 1e-12; radius <= 1e-4; radius *= 10) {
      Box box;
      box.far_charts = far_charts;
      for (int i = 0; i < n; ++i) {
        box.lo.push_back(x[i] - radius * (1 + std::abs(x[i])));
        box.hi.push_back(x[i] + radius * (1 + std::abs(x[i])));
      }
      if (KrawczykProves(system, box)) {
        certificate.proven = true;
        certificate.box = std::move(box);
        return certificate;
      }
    }
    return certificate;
  }
  const std::vector<int>& primary = system.primary_equations();
  if (static_cast<int>(primary.size()) != n || n == 0 || n > 20) return certificate;
  // An equation that is not one component of its loop (a combination left by variable
  // elimination) has no exact interval evaluation here: nothing is proven on it.
  for (int j : primary) {
    if (system.equations()[j].component < 0) return certificate;
  }

  // The preconditioner only needs to be near J(x)⁻¹: J from the loop products in double.
  Eigen::MatrixXd jacobian(n, n);
  {
    std::vector<std::vector<DualQuaternion<double>>> gradient(system.loops().size());
    for (int r = 0; r < n; ++r) {
      const Equation& eq = system.equations()[primary[r]];
      if (gradient[eq.loop].empty()) {
        system.loops()[eq.loop].EvaluateWithGradient(x, far_charts, nullptr, &gradient[eq.loop]);
      }
      for (int i = 0; i < n; ++i) {
        jacobian(r, i) = gradient[eq.loop][static_cast<size_t>(i)].component(eq.component);
      }
    }
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jacobian);
  if (!lu.isInvertible() || lu.rcond() < 1e-15) return certificate;
  const Eigen::MatrixXd precondition = lu.inverse();
  if (!precondition.allFinite()) return certificate;

  std::vector<std::vector<int>> loop_variables(system.loops().size());
  for (size_t l = 0; l < system.loops().size(); ++l) {
    for (Monomial m = system.loops()[l].variables(); m != 0; m &= m - 1) {
      loop_variables[l].push_back(std::countr_zero(m));
    }
  }
  // The first radius tried: G_i at x itself, evaluated as below, lies within a bound
  // that the values on x_i's faces, about ±radius (1 + |x_i|) away, must clear; smaller
  // radii (below its magnitude) would fail and are skipped.
  double first_radius = 1e-12;
  {
    std::vector<std::optional<LoopClosure::BoundedProduct>> loop_at_x(system.loops().size());
    Eigen::VectorXd value(n), error(n);
    for (int r = 0; r < n; ++r) {
      const Equation& eq = system.equations()[primary[r]];
      if (!loop_at_x[eq.loop]) loop_at_x[eq.loop] = system.loops()[eq.loop].EvaluateBounded(x, far_charts);
      value[r] = loop_at_x[eq.loop]->value.component(eq.component);
      error[r] = loop_at_x[eq.loop]->error.component(eq.component);
    }
    const Eigen::VectorXd magnitude = (precondition * value).cwiseAbs() + precondition.cwiseAbs() * error;
    for (int i = 0; i < n; ++i) {
      while (first_radius < 1e-5 && first_radius * (1 + std::abs(x[i])) < magnitude[i]) first_radius *= 10;
    }
  }
  // Per preconditioned equation i: the range of G_i over the corners of each face of x_i.
  std::vector<double> lo_face_min(n), lo_face_max(n), hi_face_min(n), hi_face_max(n);
  const double gamma_n = n * kUnit / (1 - n * kUnit);
  for (double radius = first_radius; radius <= 1e-4; radius *= 10) {
    Box box;
    box.far_charts = far_charts;
    box.lo.resize(n);
    box.hi.resize(n);
    for (int i = 0; i < n; ++i) {
      box.lo[i] = x[i] - radius * (1 + std::abs(x[i]));
      box.hi[i] = x[i] + radius * (1 + std::abs(x[i]));
    }
    std::fill(lo_face_min.begin(), lo_face_min.end(), INFINITY);
    std::fill(hi_face_min.begin(), hi_face_min.end(), INFINITY);
    std::fill(lo_face_max.begin(), lo_face_max.end(), -INFINITY);
    std::fill(hi_face_max.begin(), hi_face_max.end(), -INFINITY);
    // A loop's product depends only on its own variables' corner bits: evaluate it on
    // those 2^n_l corners once, instead of on all 2^n corners of the box.
    std::vector<std::vector<LoopClosure::BoundedProduct>> loop_corners(system.loops().size());
    for (int r = 0; r < n; ++r) {
      const int l = system.equations()[primary[r]].loop;
      if (loop_corners[l].empty()) loop_corners[l] = system.loops()[l].EvaluateCornersBounded(box.lo, box.hi, far_charts);
    }
    // Per equation r and corner c: f_r's value, and its error bound plus γₙ|value|.
    const int corners = 1 << n;
    Eigen::MatrixXd values(n, corners), spreads(n, corners);
    for (int r = 0; r < n; ++r) {
      const Equation& eq = system.equations()[primary[r]];
      const std::vector<int>& vars = loop_variables[eq.loop];
      const std::vector<LoopClosure::BoundedProduct>& at = loop_corners[eq.loop];
      const bool every_variable = static_cast<int>(vars.size()) == n;  // its corners are the box's
      for (int c = 0; c < corners; ++c) {
        int local = every_variable ? c : 0;
        for (size_t a = 0; !every_variable && a < vars.size(); ++a) local |= ((c >> vars[a]) & 1) << a;
        const double v = at[static_cast<size_t>(local)].value.component(eq.component);
        values(r, c) = v;
        spreads(r, c) = at[static_cast<size_t>(local)].error.component(eq.component) + gamma_n * std::abs(v);
      }
    }
    // G_i = Σ P(i, r) f_r in midpoint-radius form: the sum over the values in double
    // lies within γₙ Σ|P||value| of the exact one (a dot product of n terms, in any
    // order), and the errors add Σ|P| error. The bound's own roundings (nonnegative
    // terms, at most n + 2 ≤ 22 per term: below 10⁻¹⁴ relative) and those of sum ± bound
    // (2u of each) are added on top, so [lo, hi] holds G_i at every point of the corner's f.
    const Eigen::MatrixXd sums = precondition * values;
    const Eigen::MatrixXd bounds = precondition.cwiseAbs() * spreads;
    bool finite = true;
    for (int c = 0; c < corners; ++c) {
      for (int i = 0; i < n; ++i) {
        const double sum = sums(i, c);
        double bound = bounds(i, c) * (1 + 1e-14) + 0x1p-1070;
        bound += 2 * kUnit * (std::abs(sum) + bound);
        finite = finite && std::isfinite(sum) && std::isfinite(bound);
        const double lo = sum - bound, hi = sum + bound;
        if ((c >> i) & 1) {
          hi_face_min[i] = std::min(hi_face_min[i], lo);
          hi_face_max[i] = std::max(hi_face_max[i], hi);
        } else {
          lo_face_min[i] = std::min(lo_face_min[i], lo);
          lo_face_max[i] = std::max(lo_face_max[i], hi);
        }
      }
    }
    bool holds = finite;
    for (int i = 0; i < n && holds; ++i) {
      const bool increasing = lo_face_max[i] < 0 && hi_face_min[i] > 0;
      const bool decreasing = lo_face_min[i] > 0 && hi_face_max[i] < 0;
      holds = increasing || decreasing;
    }
    if (holds) {
      certificate.proven = true;
      certificate.box = std::move(box);
      return certificate;
    }
  }
  return certificate;
}

}  // namespace constraint
