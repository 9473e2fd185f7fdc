#include "constraint/system/box.h"

#include <algorithm>

namespace constraint {

double Box::MaxWidth() const {
  double w = 0.0;
  for (size_t i = 0; i < lo.size(); ++i) w = std::max(w, hi[i] - lo[i]);
  return w;
}

std::vector<double> Box::Center() const {
  std::vector<double> c(lo.size());
  for (size_t i = 0; i < lo.size(); ++i) c[i] = 0.5 * (lo[i] + hi[i]);
  return c;
}

bool Box::Contains(const std::vector<double>& x, double tolerance) const {
  for (size_t i = 0; i < lo.size(); ++i) {
    if (x[i] < lo[i] - tolerance || x[i] > hi[i] + tolerance) return false;
  }
  return true;
}

}  // namespace constraint
