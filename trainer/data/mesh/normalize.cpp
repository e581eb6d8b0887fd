#include "trainer/data/mesh/normalize.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/mesh/text_scan.h"

namespace ptn::data {
namespace {

// Parses "+x", "-Y", "z", ... into a unit axis.
Eigen::Vector3f parse_axis(std::string_view spec, const char* role) {
  float sign = 1;
  std::string_view letter = spec;
  if (!letter.empty() && (letter.front() == '+' || letter.front() == '-')) {
    sign = letter.front() == '-' ? -1.0f : 1.0f;
    letter.remove_prefix(1);
  }
  const auto bad = [&] {
    return DataError(std::string("axes: bad ") + role + " axis " + text::quote(spec) + " (expected +x, -y, ...)");
  };
  if (letter.size() != 1) throw bad();
  Eigen::Vector3f axis = Eigen::Vector3f::Zero();
  switch (letter.front()) {
    case 'x':
    case 'X': axis.x() = sign; break;
    case 'y':
    case 'Y': axis.y() = sign; break;
    case 'z':
    case 'Z': axis.z() = sign; break;
    default: throw bad();
  }
  return axis;
}

}  // namespace

Eigen::Matrix3f axes_to_volume(std::string_view up, std::string_view front) {
  const Eigen::Vector3f u = parse_axis(up, "up");
  const Eigen::Vector3f f = parse_axis(front, "front");
  if (u.cross(f).isZero())
    throw DataError("axes: up '" + std::string(up) + "' and front '" + std::string(front) + "' are parallel");
  // Rows are the source directions that become p0, p1, p2: p0 = -front (front faces -p0),
  // p1 = up, p2 = p0 x p1 so that the frame stays right-handed (a rotation, not a mirror).
  Eigen::Matrix3f m;
  m.row(0) = -f.transpose();
  m.row(1) = u.transpose();
  m.row(2) = (-f).cross(u).transpose();
  return m;
}

void transform_mesh(Mesh& mesh, const Eigen::Matrix3f& m) {
  for (auto& v : mesh.vertices) v = m * v;
}

void normalize_mesh(Mesh& mesh, float margin) {
  if (!(margin >= 0.0f && margin < 1.0f)) throw DataError("normalize_mesh: margin must be in [0, 1)");
  if (mesh.triangles.empty()) throw DataError("normalize_mesh: mesh has no faces");
  // Double throughout: a model far from the origin keeps its precision and no extent overflows.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& t : mesh.triangles) {
    for (auto i : t) {
      if (i >= mesh.vertices.size()) throw DataError("normalize_mesh: triangle index out of range");
      const Eigen::Vector3d v = mesh.vertices[i].cast<double>();
      if (!v.allFinite()) throw DataError("normalize_mesh: vertex " + std::to_string(i) + " is not finite");
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0.0)) throw DataError("normalize_mesh: mesh has zero extent");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double scale = 2.0 * (1.0 - margin) / extent;
  for (auto& v : mesh.vertices) v = ((v.cast<double>() - centre) * scale).cast<float>();
}

}  // namespace ptn::data
