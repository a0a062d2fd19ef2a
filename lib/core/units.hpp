// The model's unit system and its conversions to SI, in one place for every tool and plot.
// Base units (Ferdowsi et al., section II; DESIGN.md section 2): length L0 = 150 um, time
// t0 = 1 s, mass M0 = 1 kg. Everything else is derived from these three, so a change of L0
// changes every printed SI value consistently.
#pragma once

namespace gouge::units {

inline constexpr double kLength = 150e-6;  // L0 in m
inline constexpr double kTime = 1.0;       // t0 in s
inline constexpr double kMass = 1.0;       // M0 in kg

inline constexpr double kVelocity = kLength / kTime;                   // m/s (150 um/s)
inline constexpr double kForce = kMass * kLength / (kTime * kTime);     // N (1.5e-4 N)
inline constexpr double kStress = kMass / (kLength * kTime * kTime);   // Pa (6666.67 Pa)
inline constexpr double kDensity = kMass / (kLength * kLength * kLength);  // kg/m^3 (2.963e11)
inline constexpr double kFrequency = 1.0 / kTime;                      // Hz

// Unit names as written into file headers and HDF5 `unit` attributes.
inline constexpr const char* kSystemName = "model units L0 = 150e-6 m, t0 = 1 s, M0 = 1 kg";
inline constexpr const char* kLengthName = "L0 (150e-6 m)";
inline constexpr const char* kTimeName = "t0 (1 s)";
inline constexpr const char* kForceName = "M0 L0 / t0^2 (1.5e-4 N)";
inline constexpr const char* kStressName = "M0 / (L0 t0^2) (6666.67 Pa)";
inline constexpr const char* kDensityName = "M0 / L0^3 (2.963e11 kg/m^3)";
inline constexpr const char* kVelocityName = "L0 / t0 (150e-6 m/s)";

inline constexpr double to_pascal(double stress) { return stress * kStress; }
inline constexpr double to_gigapascal(double stress) { return stress * kStress * 1e-9; }
inline constexpr double to_kg_per_m3(double density) { return density * kDensity; }
inline constexpr double to_m_per_s(double velocity) { return velocity * kVelocity; }

}  // namespace gouge::units
