#include "ports/sim/ccd_intersect.hpp"

#include <ccd/ccd.h>

namespace skyray::sim {
namespace {

struct Segment {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
};

Eigen::Vector3d to_eigen(const ccd_vec3_t* v) { return Eigen::Vector3d(v->v[0], v->v[1], v->v[2]); }
void to_ccd(const Eigen::Vector3d& e, ccd_vec3_t* v) {
  v->v[0] = e.x();
  v->v[1] = e.y();
  v->v[2] = e.z();
}

void support_prism(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  to_ccd(prism_support(*static_cast<const ConvexPrism*>(obj), to_eigen(dir)), out);
}
void support_segment(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Segment& s = *static_cast<const Segment*>(obj);
  const Eigen::Vector3d d = to_eigen(dir);
  to_ccd(s.a.dot(d) >= s.b.dot(d) ? s.a : s.b, out);
}

ccd_t make_ccd(ccd_support_fn s1, ccd_support_fn s2) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = s1;
  ccd.support2 = s2;
  ccd.max_iterations = 100;
  ccd.epa_tolerance = 1e-6;
  return ccd;
}

}  // namespace

bool segment_intersects_prism(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const ConvexPrism& p) {
  const Segment seg{a, b};
  const ccd_t ccd = make_ccd(support_segment, support_prism);
  return ccdGJKIntersect(&seg, &p, &ccd) != 0;
}

bool prisms_intersect(const ConvexPrism& p, const ConvexPrism& q) {
  const ccd_t ccd = make_ccd(support_prism, support_prism);
  return ccdGJKIntersect(&p, &q, &ccd) != 0;
}

}  // namespace skyray::sim
