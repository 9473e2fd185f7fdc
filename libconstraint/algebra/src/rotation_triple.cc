#include "constraint/algebra/rotation_triple.h"

#include <algorithm>

namespace constraint {
namespace {

using Vector = std::array<Interval, 3>;
using Matrix = std::array<Vector, 3>;  // rows

Interval Square(Interval a) {
  const Interval p = a * a;
  return {std::max(0.0, p.lo()), p.hi()};
}

// The part of x in [-1, 1], where a cosine or sine lies (x meets it: it encloses one).
Interval UnitPart(Interval x) { return {std::max(-1.0, x.lo()), std::min(1.0, x.hi())}; }

bool Empty(const AngleEnclosure& e) { return e.cos.lo() > e.cos.hi() || e.sin.lo() > e.sin.hi(); }

bool Meet(Interval a, Interval b) { return a.lo() <= b.hi() && b.lo() <= a.hi(); }

Interval Hull(Interval a, Interval b) { return {std::min(a.lo(), b.lo()), std::max(a.hi(), b.hi())}; }

// The rotation matrix of q/|q|, every entry enclosing its value for any q in the
// intervals (std::nullopt: |q| may be zero).
std::optional<Matrix> RotationOf(const Quaternion<Interval>& q) {
  const Interval ww = Square(q.w), xx = Square(q.x), yy = Square(q.y), zz = Square(q.z);
  const Interval n = ww + xx + yy + zz;
  if (!n.IsPositive()) return std::nullopt;
  const Interval two(2.0);
  const Interval xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y,
                 wz = q.w * q.z;
  Matrix m;
  m[0] = {(ww + xx - yy - zz) / n, two * (xy - wz) / n, two * (xz + wy) / n};
  m[1] = {two * (xy + wz) / n, (ww - xx + yy - zz) / n, two * (yz - wx) / n};
  m[2] = {two * (xz - wy) / n, two * (yz + wx) / n, (ww - xx - yy + zz) / n};
  return m;
}

Vector Times(const Matrix& m, const Vector& v) {
  Vector out;
  for (int i = 0; i < 3; ++i) out[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return out;
}

Vector TransposeTimes(const Matrix& m, const Vector& v) {
  Vector out;
  for (int i = 0; i < 3; ++i) out[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
  return out;
}

// r_z(θ) v for θ given by its cosine and sine.
Vector TurnedAboutZ(const Vector& v, Interval c, Interval s) {
  return {c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]};
}

// The angle that turns (from_x, from_y) about z onto the direction of (to_x, to_y),
// where the two have the same length (as they do at a solution): its cosine is
// from·to / |from|² and its sine from × to / |from|². Free where |from| may be zero.
AngleEnclosure TurnBetween(const Vector& from, const Vector& to) {
  const Interval n = Square(from[0]) + Square(from[1]);
  if (!n.IsPositive()) return {};
  return {UnitPart((from[0] * to[0] + from[1] * to[1]) / n), UnitPart((from[0] * to[1] - from[1] * to[0]) / n),
          false};
}

// The roots of p cos b + q sin b = r: (cos b, sin b) = (p r ∓ q d, q r ± p d) / ρ² with
// ρ² = p² + q² and d = √(ρ² − r²); two, one where they meet, none where ρ² < r².
// std::nullopt: ρ² may be zero, and b is not bounded.
std::optional<std::vector<AngleEnclosure>> Roots(Interval p, Interval q, Interval r) {
  const Interval rho2 = Square(p) + Square(q);
  if (!rho2.IsPositive()) return std::nullopt;
  const Interval d2 = rho2 - Square(r);
  if (d2.hi() < 0.0) return std::vector<AngleEnclosure>{};
  const Interval d = Sqrt(d2);
  AngleEnclosure roots[2] = {
      {UnitPart((p * r - q * d) / rho2), UnitPart((q * r + p * d) / rho2), false},
      {UnitPart((p * r + q * d) / rho2), UnitPart((q * r - p * d) / rho2), false},
  };
  int count = 2;
  if (Empty(roots[1])) count = 1;
  if (Empty(roots[0])) roots[0] = roots[1], --count;
  if (count == 2 && Meet(roots[0].cos, roots[1].cos) && Meet(roots[0].sin, roots[1].sin)) {
    roots[0] = {Hull(roots[0].cos, roots[1].cos), Hull(roots[0].sin, roots[1].sin), false};
    count = 1;
  }
  return std::vector<AngleEnclosure>(roots, roots + count);
}

// The translation of a rigid motion r + ε d on the Study quadric: 2 d r̄ / |r|² (its
// vector part; std::nullopt: |r| may be zero).
std::optional<Vector> TranslationOf(const DualQuaternion<Interval>& g) {
  const Interval n = Square(g.real.w) + Square(g.real.x) + Square(g.real.y) + Square(g.real.z);
  if (!n.IsPositive()) return std::nullopt;
  const Quaternion<Interval> t = g.dual * g.real.Conjugate();
  const Interval two(2.0);
  return Vector{two * t.x / n, two * t.y / n, two * t.z / n};
}

Vector Plus(const Vector& x, const Vector& y) { return {x[0] + y[0], x[1] + y[1], x[2] + y[2]}; }

bool TurnsAboutZ(const Quaternion<Interval>& q) { return q.x.IsExactZero() && q.y.IsExactZero(); }

}  // namespace

std::optional<std::vector<std::array<AngleEnclosure, 3>>> EncloseRotationTriple(const Quaternion<Interval>& k1,
                                                                                const Quaternion<Interval>& k2,
                                                                                const Quaternion<Interval>& h) {
  const std::optional<Matrix> a = RotationOf(k1), b = RotationOf(k2), m = RotationOf(h);
  if (!a || !b || !m) return std::nullopt;
  // r_z(a) A r_z(b) B r_z(c) = M. The outer turns keep z, so zᵀ M z = uᵀ r_z(b) v with
  // u = Aᵀz and v = B z: p cos b + q sin b = r.
  const Vector u = (*a)[2];
  const Vector v = {(*b)[0][2], (*b)[1][2], (*b)[2][2]};
  const Interval p = u[0] * v[0] + u[1] * v[1], q = u[1] * v[0] - u[0] * v[1];
  const Interval r = (*m)[2][2] - u[2] * v[2];
  const std::optional<std::vector<AngleEnclosure>> roots = Roots(p, q, r);
  if (!roots) return std::nullopt;  // the middle axis may be parallel to an outer one
  std::vector<std::array<AngleEnclosure, 3>> out;
  // a from where c's axis goes, M z = r_z(a) A r_z(b) v; c from where a's axis comes
  // from, Mᵀz = r_z(−c) Bᵀ r_z(−b) u.
  const Vector mz = {(*m)[0][2], (*m)[1][2], (*m)[2][2]};
  const Vector mtz = (*m)[2];
  for (const AngleEnclosure& eb : *roots) {
    const AngleEnclosure ea = TurnBetween(Times(*a, TurnedAboutZ(v, eb.cos, eb.sin)), mz);
    const AngleEnclosure minus_c = TurnBetween(TransposeTimes(*b, TurnedAboutZ(u, eb.cos, -eb.sin)), mtz);
    const AngleEnclosure ec = minus_c.free ? minus_c : AngleEnclosure{minus_c.cos, -minus_c.sin, false};
    if (!Empty(ea) && !Empty(ec)) out.push_back({ea, eb, ec});
  }
  return out;
}

std::optional<std::vector<std::array<AngleEnclosure, 3>>> EncloseParallelTriple(
    const DualQuaternion<Interval>& k1, const DualQuaternion<Interval>& k2, const DualQuaternion<Interval>& h) {
  if (!TurnsAboutZ(k1.real) || !TurnsAboutZ(k2.real)) return std::nullopt;
  const std::optional<Matrix> a = RotationOf(k1.real), b = RotationOf(k2.real), m = RotationOf(h.real);
  const std::optional<Vector> t1 = TranslationOf(k1), t2 = TranslationOf(k2), p = TranslationOf(h);
  if (!a || !b || !m || !t1 || !t2 || !p) return std::nullopt;
  // r_z(a) (A, t₁) r_z(b) (B, t₂) r_z(c) = (M, p) takes c's axis through the origin to
  // r_z(a) (A r_z(b) t₂ + t₁) = p. A turns about z, so across the axes
  // |t₁|² + |t₂|² + 2 uᵀ r_z(b) t₂ = |p|² with u = Aᵀ t₁: P cos b + Q sin b = R.
  const Vector u = TransposeTimes(*a, *t1);
  const Vector& v = *t2;
  const Interval cp = u[0] * v[0] + u[1] * v[1], cq = u[1] * v[0] - u[0] * v[1];
  const Interval across = Square((*p)[0]) + Square((*p)[1]);
  const Interval half(0.5);
  const Interval cr = half * (across - Square((*t1)[0]) - Square((*t1)[1]) - Square(v[0]) - Square(v[1]));
  const std::optional<std::vector<AngleEnclosure>> roots = Roots(cp, cq, cr);
  if (!roots) return std::nullopt;  // a link may have no length across the axes
  std::vector<std::array<AngleEnclosure, 3>> out;
  const Vector mx = {(*m)[0][0], (*m)[1][0], (*m)[2][0]};
  const Vector x = {Interval(1.0), Interval(0.0), Interval(0.0)};
  for (const AngleEnclosure& eb : *roots) {
    // a turns A r_z(b) t₂ + t₁ onto p; then r_z(c) x = Bᵀ r_z(−b) Aᵀ r_z(−a) M x.
    const AngleEnclosure ea = TurnBetween(Plus(Times(*a, TurnedAboutZ(v, eb.cos, eb.sin)), *t1), *p);
    AngleEnclosure ec;
    if (!ea.free) {
      const Vector back = TransposeTimes(
          *b, TurnedAboutZ(TransposeTimes(*a, TurnedAboutZ(mx, ea.cos, -ea.sin)), eb.cos, -eb.sin));
      ec = TurnBetween(x, back);
    }
    if (!Empty(ea) && !Empty(ec)) out.push_back({ea, eb, ec});
  }
  return out;
}

}  // namespace constraint
