// Spring-damper contact between the endpoint and an obstacle.
#include "tendril/sim/obstacle.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tendril::sim {
namespace {

void check_contact_params(const char* what, double k, double c) {
  if (!(k > 0) || !std::isfinite(k) || !(c >= 0) || !std::isfinite(c)) {
    std::ostringstream s;
    s << what << ": stiffness " << k << " N/m must be > 0 and damping " << c
      << " N s/m >= 0, both finite";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

Obstacle half_space(const Vec3<double>& point_m, const Vec3<double>& normal,
                    double stiffness_n_m, double damping_n_s_m) {
  check_contact_params("half-space obstacle", stiffness_n_m, damping_n_s_m);
  const double n = norm(normal);
  if (!(n > 0) || !std::isfinite(n)) throw std::invalid_argument("half-space obstacle: normal must be non-zero");
  return Obstacle{Obstacle::Shape::HalfSpace, point_m, (1.0 / n) * normal, 0.0, stiffness_n_m,
                  damping_n_s_m};
}

Obstacle sphere(const Vec3<double>& centre_m, double radius_m, double stiffness_n_m,
                double damping_n_s_m) {
  check_contact_params("sphere obstacle", stiffness_n_m, damping_n_s_m);
  if (!(radius_m > 0) || !std::isfinite(radius_m)) {
    std::ostringstream s;
    s << "sphere obstacle: radius " << radius_m << " m must be > 0";
    throw std::invalid_argument(s.str());
  }
  return Obstacle{Obstacle::Shape::Sphere, centre_m, Vec3<double>{{0, 0, 1}}, radius_m,
                  stiffness_n_m, damping_n_s_m};
}

Contact contact(const Obstacle& o, const Vec3<double>& p_m, const Vec3<double>& v_m_s) {
  Vec3<double> n = o.normal;
  double depth = 0;
  if (o.shape == Obstacle::Shape::HalfSpace) {
    depth = -dot(p_m - o.point_m, n);
  } else {
    const Vec3<double> d = p_m - o.point_m;
    const double dist = norm(d);
    depth = o.radius_m - dist;
    n = dist > 0 ? (1.0 / dist) * d : Vec3<double>{{0, 0, 1}};
  }
  if (!(depth > 0)) return Contact{false, 0.0, Vec3<double>{}};
  const double f = o.stiffness_n_m * depth - o.damping_n_s_m * dot(v_m_s, n);
  return Contact{true, depth, f > 0 ? f * n : Vec3<double>{}};
}

}  // namespace tendril::sim
