// GNSS observation simulation from real broadcast ephemerides.
// Pseudorange per signal (the models RTKLIB 2.4.3 b34 and core/ use, so a
// noise-free open-sky run solves to the truth):
//   P = rho + c (dtr - dts) + c TGD + I (fL1/f)^2 + T + ISB_sys + delay + eps
//   rho  exact light-time solution with the Earth rotated during the flight
//        (Sagnac), satellite position/clock from core/gnss/kepler_orbit
//        (IS-GPS-200 20.3.3.4.3), ephemeris chosen like RTKLIB seleph;
//   dts  broadcast clock incl. the relativistic term;
//   TGD  group delay of the first ephemeris of the satellite (GPS TGD,
//        Galileo BGD E5b/E1, BDS TGD1), the term RTKLIB's prange removes;
//   I    GPS Klobuchar at L1 (IS-GPS-200 20.3.3.5.2.5), scaled to B1I for BDS;
//   T    Saastamoinen, standard atmosphere (RTKLIB tropmodel);
//   dtr  receiver clock: offset + drift + random walk (noise on);
//   delay NLOS extra path from signal_path.hpp; eps thermal noise + multipath.
#pragma once
#include <string>
#include <vector>

#include "core/gnss/ephemeris.hpp"
#include "core/gnss/sat_id.hpp"
#include "core/time/gnss_time.hpp"
#include "ports/rinex/rinex_nav_reader.hpp"
#include "ports/sim/pose_sensors.hpp"
#include "ports/sim/scene.hpp"
#include "ports/sim/signal_path.hpp"

namespace skyray::sim {

struct GnssSimConfig {
  GnssTime t0;                 ///< GPST of drive time 0
  double duration_s = 60.0;
  double rate_hz = 1.0;
  SystemMask systems = 0;      ///< which constellations to simulate
  bool noise = true;
  std::uint64_t seed = 0;
  double min_elevation_deg = 5.0;  ///< receiver tracking mask
  double cn0_track_threshold_dbhz = 24.0;
  /// C/N0 model. kClean: LOS 34 + 14 sin(el)^0.7, reflection loss 6-12 dB per
  /// track, 1 dB noise. kUrban adds what a car's patch antenna in a city sees
  /// (a per-track offset, slow fading, a wider reflection loss), roughly fitted
  /// to the UrbanNav TST 2019 drive (docs/simulator.md "C/N0 realism"). Its
  /// draws come from their own stream, so the drive and the signal paths (the
  /// NLOS truth) are those of the clean model for the same seed; what C/N0
  /// decides differs (which satellites are tracked, their code noise).
  enum class Cn0Model { kClean, kUrban } cn0_model = Cn0Model::kClean;
  Geodetic enu_origin;
};

/// One satellite at one epoch: the truth and the written measurement.
struct SatEpoch {
  double t_s = 0.0;        ///< drive time of the epoch (true reception time)
  SatId sat;
  Eigen::Vector3d antenna_enu = Eigen::Vector3d::Zero();
  Eigen::Vector3d sat_enu = Eigen::Vector3d::Zero();  ///< Earth-fixed at reception
  double az_deg = 0.0, el_deg = 0.0;
  SignalPath path;
  bool tracked = false;
  double pr_m = 0.0, cp_cyc = 0.0, dop_hz = 0.0, cn0_dbhz = 0.0;
  bool lli = false;        ///< loss of lock since the previous epoch
};

struct GnssEpoch {
  GnssTime rx_time;        ///< receiver clock time tag (what RINEX holds)
  double t_s = 0.0;
  std::vector<SatEpoch> sats;  ///< every satellite above the horizon with an ephemeris
};

/// Simulates every epoch. nav must be finalize()d.
std::vector<GnssEpoch> simulate_gnss(const Scene& scene, const VehicleRig& rig, const ports::NavData& nav,
                                     const GnssSimConfig& cfg);

/// Carrier frequency of the simulated signal (GPS/GAL L1 C/E1 C, BDS B1I).
double signal_frequency_hz(GnssSystem sys);

}  // namespace skyray::sim
