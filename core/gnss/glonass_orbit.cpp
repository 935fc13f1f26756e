#include "core/gnss/glonass_orbit.hpp"

#include <cmath>

#include "core/gnss/constants.hpp"

namespace skyray {
namespace {

constexpr double kStep_s = 60.0;

// State derivative in PZ-90 (rotating frame): J2 term, centrifugal and Coriolis
// terms, plus the broadcast lunisolar acceleration.
void derivative(const double x[6], const double acc[3], double xdot[6]) {
  const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const double r3 = r2 * std::sqrt(r2);
  const double w2 = kOmegaEarthGlo_radps * kOmegaEarthGlo_radps;
  if (r2 <= 0.0) {
    for (int i = 0; i < 6; ++i) xdot[i] = 0.0;
    return;
  }
  const double a = 1.5 * kGloJ2 * kMuGlo_m3ps2 * kGloEarthRadius_m * kGloEarthRadius_m / r2 / r3;
  const double b = 5.0 * x[2] * x[2] / r2;
  const double c = -kMuGlo_m3ps2 / r3 - a * (1.0 - b);
  xdot[0] = x[3];
  xdot[1] = x[4];
  xdot[2] = x[5];
  xdot[3] = (c + w2) * x[0] + 2.0 * kOmegaEarthGlo_radps * x[4] + acc[0];
  xdot[4] = (c + w2) * x[1] - 2.0 * kOmegaEarthGlo_radps * x[3] + acc[1];
  xdot[5] = (c - 2.0 * a) * x[2] + acc[2];
}

void rk4_step(double h, double x[6], const double acc[3]) {
  double k1[6], k2[6], k3[6], k4[6], w[6];
  derivative(x, acc, k1);
  for (int i = 0; i < 6; ++i) w[i] = x[i] + k1[i] * h / 2.0;
  derivative(w, acc, k2);
  for (int i = 0; i < 6; ++i) w[i] = x[i] + k2[i] * h / 2.0;
  derivative(w, acc, k3);
  for (int i = 0; i < 6; ++i) w[i] = x[i] + k3[i] * h;
  derivative(w, acc, k4);
  for (int i = 0; i < 6; ++i) x[i] += (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) * h / 6.0;
}

}  // namespace

OrbitClock glonass_position(const GnssTime& t, const GlonassEphemeris& g) {
  OrbitClock out;
  double dt = diff_s(t, g.toe);
  out.clock_s = -g.taun_s + g.gamn * dt;
  double x[6] = {g.pos_m[0], g.pos_m[1], g.pos_m[2], g.vel_mps[0], g.vel_mps[1], g.vel_mps[2]};
  // Bounded loop: |dt| is limited by ephemeris selection to 1800 s (31 steps);
  // a hostile toe still cannot make this spin for long.
  if (!(std::fabs(dt) < 86400.0)) return out;
  for (double h = dt < 0.0 ? -kStep_s : kStep_s; std::fabs(dt) > 1e-9; dt -= h) {
    if (std::fabs(dt) < kStep_s) h = dt;
    rk4_step(h, x, g.acc_mps2);
  }
  out.pos_ecef_m = {x[0], x[1], x[2]};
  out.variance_m2 = kGlonassEphemerisVariance_m2;
  out.ok = true;
  return out;
}

double glonass_clock(const GnssTime& t, const GlonassEphemeris& g) {
  const double ts = diff_s(t, g.toe);
  double tc = ts;
  for (int i = 0; i < 2; ++i) tc = ts - (-g.taun_s + g.gamn * tc);
  return -g.taun_s + g.gamn * tc;
}

}  // namespace skyray
