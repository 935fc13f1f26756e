// Physical and system constants (docs/algorithms.md section 0; values as the
// ICDs give them and as RTKLIB 2.4.3 b34 uses them).
#pragma once

namespace skyray {

constexpr double kSpeedOfLight_mps = 299792458.0;
constexpr double kOmegaEarthGps_radps = 7.2921151467e-5;  // WGS84, also Galileo
constexpr double kOmegaEarthBds_radps = 7.292115e-5;      // CGCS2000
constexpr double kOmegaEarthGlo_radps = 7.292115e-5;      // PZ-90
constexpr double kMuGps_m3ps2 = 3.9860050e14;
constexpr double kMuGal_m3ps2 = 3.986004418e14;
constexpr double kMuBds_m3ps2 = 3.986004418e14;
constexpr double kMuGlo_m3ps2 = 3.9860044e14;
constexpr double kGloEarthRadius_m = 6378136.0;
constexpr double kGloJ2 = 1.0826257e-3;

constexpr double kFreqL1_hz = 1575.42e6;   // GPS L1, Galileo E1, BDS B1C, QZSS L1
constexpr double kFreqL2_hz = 1227.60e6;
constexpr double kFreqL5_hz = 1176.45e6;   // L5, E5a, B2a
constexpr double kFreqE6_hz = 1278.75e6;   // E6, QZSS LEX
constexpr double kFreqE5b_hz = 1207.14e6;  // E5b, B2I/B2b
constexpr double kFreqE5ab_hz = 1191.795e6;
constexpr double kFreqS_hz = 2492.028e6;   // IRNSS S
constexpr double kFreqB1I_hz = 1561.098e6;
constexpr double kFreqB3_hz = 1268.52e6;
constexpr double kFreqG1_hz = 1602.0e6;
constexpr double kFreqG1Step_hz = 0.5625e6;
constexpr double kFreqG2_hz = 1246.0e6;
constexpr double kFreqG2Step_hz = 0.4375e6;
constexpr double kFreqG3_hz = 1202.025e6;

}  // namespace skyray
