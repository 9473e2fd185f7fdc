// Face geometry of parts: planes, cylinders, cones, spheres and their frames.
#include "constraint/step/part_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomLib_IsPlanarSurface.hxx>
#include <Bnd_Box.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <Standard_Failure.hxx>
#include <TopAbs_Orientation.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Ax3.hxx>
#include <gp_Cone.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>
#include <gp_Sphere.hxx>

#include "occt_convert.h"

namespace constraint::step {

using internal::ToVector;

std::string_view FaceKindName(FaceKind kind) {
  switch (kind) {
    case FaceKind::kPlane: return "plane";
    case FaceKind::kCylinder: return "cylinder";
    case FaceKind::kCone: return "cone";
    case FaceKind::kSphere: return "sphere";
    case FaceKind::kTorus: return "torus";
    case FaceKind::kOther: break;
  }
  return "other surface";
}

Frame FaceFeature::ToFrame() const {
  Frame frame;
  frame.origin = point;
  frame.z = direction;
  frame.x = x;
  return frame;
}

namespace {

struct Circle {
  Eigen::Vector3d centre, normal;
  double radius;
};

// The circle through three points, if they are not collinear.
std::optional<Circle> CircleThrough(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                    const Eigen::Vector3d& p3) {
  const Eigen::Vector3d a = p1 - p3, b = p2 - p3, n = a.cross(b);
  if (n.squaredNorm() <= 1e-24 * a.squaredNorm() * b.squaredNorm()) return std::nullopt;
  const Eigen::Vector3d c = p3 + (a.squaredNorm() * b - b.squaredNorm() * a).cross(n) / (2 * n.squaredNorm());
  return Circle{c, n.normalized(), (p1 - c).norm()};
}

constexpr int kSamples = 5;
using Grid = std::array<std::array<Eigen::Vector3d, kSamples>, kSamples>;  // [i along u][j along v]

// A circle through every point of a row of the grid (along u when `along_u`), else none.
std::optional<Circle> RowCircle(const Grid& grid, bool along_u, int row, double tol) {
  auto at = [&](int k) -> const Eigen::Vector3d& { return along_u ? grid[k][row] : grid[row][k]; };
  const auto circle = CircleThrough(at(0), at(kSamples / 2), at(kSamples - 1));
  if (!circle) return std::nullopt;
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Vector3d d = at(k) - circle->centre;
    if (std::abs(d.norm() - circle->radius) > tol || std::abs(d.dot(circle->normal)) > tol) return std::nullopt;
  }
  return circle;
}

// A cylinder through the whole grid of a free-form face (a B-spline exported for a
// cylinder): its iso-curves in one direction are circles of one radius on one axis.
bool FitCylinder(const Grid& grid, double tol, FaceFeature* f) {
  for (bool along_u : {true, false}) {
    const auto c1 = RowCircle(grid, along_u, 0, tol);
    const auto c2 = RowCircle(grid, along_u, kSamples - 1, tol);
    if (!c1 || !c2 || std::abs(c1->radius - c2->radius) > tol) continue;
    if (c1->normal.cross(c2->normal).norm() > 1e-6) continue;
    const Eigen::Vector3d axis = c1->normal;
    if ((c2->centre - c1->centre).cross(axis).norm() > tol) continue;
    double lo = INFINITY, hi = -INFINITY;
    bool on = true;
    for (const auto& column : grid) {
      for (const Eigen::Vector3d& p : column) {
        const Eigen::Vector3d d = p - c1->centre;
        on = on && std::abs(d.cross(axis).norm() - c1->radius) <= tol;
        lo = std::min(lo, d.dot(axis));
        hi = std::max(hi, d.dot(axis));
      }
    }
    if (!on) continue;
    f->kind = FaceKind::kCylinder;
    f->direction = axis;
    f->radius = 0.5 * (c1->radius + c2->radius);
    f->point = c1->centre + 0.5 * (lo + hi) * axis;
    f->length = hi - lo;
    Eigen::Index i;
    axis.cwiseAbs().minCoeff(&i);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    f->x = (e - e.dot(axis) * axis).normalized();
    return true;
  }
  return false;
}

FaceFeature Describe(const TopoDS_Face& face, int index) {
  FaceFeature f;
  f.index = index;
  BRepAdaptor_Surface surface(face);  // the face's location applied
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
  BRepTools::UVBounds(face, u1, u2, v1, v2);
  const double v_mid = 0.5 * (v1 + v2);
  // The surface normal Du × Dv, reversed on a reversed face: outward for a solid.
  auto outward_normal = [&]() -> Eigen::Vector3d {
    gp_Pnt p;
    gp_Vec du, dv;
    surface.D1(0.5 * (u1 + u2), v_mid, p, du, dv);
    Eigen::Vector3d n = ToVector(du).cross(ToVector(dv)).normalized();
    return face.Orientation() == TopAbs_REVERSED ? Eigen::Vector3d(-n) : n;
  };
  auto set_axes = [&f](const gp_Ax3& ax) {
    f.direction = ToVector(ax.Direction());
    f.x = ToVector(ax.XDirection());
  };
  switch (surface.GetType()) {
    case GeomAbs_Plane: {
      const gp_Ax3 ax = surface.Plane().Position();
      f.kind = FaceKind::kPlane;
      f.point = ToVector(surface.Value(0.5 * (u1 + u2), v_mid));
      f.x = ToVector(ax.XDirection());
      f.direction = outward_normal();
      break;
    }
    case GeomAbs_Cylinder: {
      const gp_Cylinder cylinder = surface.Cylinder();
      f.kind = FaceKind::kCylinder;
      set_axes(cylinder.Position());
      f.radius = cylinder.Radius();
      f.point = ToVector(cylinder.Location()) + v_mid * f.direction;
      f.length = v2 - v1;
      break;
    }
    case GeomAbs_Cone: {
      const gp_Cone cone = surface.Cone();
      f.kind = FaceKind::kCone;
      set_axes(cone.Position());
      // v runs along the generatrix: its axial component is v·cos(semi-angle).
      f.point = ToVector(cone.Location()) + v_mid * std::cos(cone.SemiAngle()) * f.direction;
      f.length = (v2 - v1) * std::cos(cone.SemiAngle());
      break;
    }
    case GeomAbs_Sphere: {
      const gp_Sphere sphere = surface.Sphere();
      f.kind = FaceKind::kSphere;
      set_axes(sphere.Position());
      f.radius = sphere.Radius();
      f.point = ToVector(sphere.Location());
      break;
    }
    case GeomAbs_Torus: f.kind = FaceKind::kTorus; break;
    default: {
      // Free-form faces that are planes or cylinders within a tolerance relative to
      // their size (CAD systems export exact rational B-splines for them).
      Grid grid;
      for (int i = 0; i < kSamples; ++i) {
        for (int j = 0; j < kSamples; ++j) {
          grid[i][j] = ToVector(surface.Value(u1 + (u2 - u1) * i / (kSamples - 1),
                                              v1 + (v2 - v1) * j / (kSamples - 1)));
        }
      }
      const double size = (grid[0][0] - grid[kSamples - 1][kSamples - 1]).norm() +
                          (grid[0][kSamples - 1] - grid[kSamples - 1][0]).norm();
      const double tol = std::max(1e-7, 1e-7 * size);
      GeomLib_IsPlanarSurface planar(BRep_Tool::Surface(face), tol);
      if (planar.IsPlanar()) {
        f.kind = FaceKind::kPlane;
        f.point = ToVector(surface.Value(0.5 * (u1 + u2), v_mid));
        f.direction = outward_normal();
        f.x = ToVector(planar.Plan().Position().XDirection());
        f.x = (f.x - f.x.dot(f.direction) * f.direction).normalized();
      } else if (!FitCylinder(grid, tol, &f)) {
        f.kind = FaceKind::kOther;
      }
      break;
    }
  }
  Bnd_Box box;
  BRepBndLib::Add(face, box, /*useTriangulation=*/false);
  if (!box.IsVoid()) {
    double x1, y1, z1, x2, y2, z2;
    box.Get(x1, y1, z1, x2, y2, z2);
    f.box_min = {x1, y1, z1};
    f.box_max = {x2, y2, z2};
  }
  return f;
}

}  // namespace

std::vector<FaceFeature> FaceFeatures(const TopoDS_Shape& shape) {
  std::vector<FaceFeature> features;
  if (shape.IsNull()) return features;
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  features.reserve(faces.Extent());
  for (int i = 1; i <= faces.Extent(); ++i) {
    try {
      features.push_back(Describe(TopoDS::Face(faces(i)), i));
    } catch (const Standard_Failure&) {
      FaceFeature unknown;  // a face OpenCASCADE cannot evaluate joins nothing
      unknown.index = i;
      features.push_back(unknown);
    }
  }
  return features;
}

FaceFeature Transformed(const FaceFeature& feature, const Eigen::Matrix4d& t) {
  FaceFeature f = feature;
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const Eigen::Vector3d p = t.topRightCorner<3, 1>();
  f.point = r * feature.point + p;
  f.direction = r * feature.direction;
  f.x = r * feature.x;
  // The box of the transformed corners encloses the transformed face.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? feature.box_max.x() : feature.box_min.x(),
                                 (c & 2) ? feature.box_max.y() : feature.box_min.y(),
                                 (c & 4) ? feature.box_max.z() : feature.box_min.z());
    const Eigen::Vector3d q = r * corner + p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  f.box_min = lo;
  f.box_max = hi;
  return f;
}

}  // namespace constraint::step
