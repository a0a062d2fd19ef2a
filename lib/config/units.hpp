// Model units of the configuration keys and of the quantities the files store, in one place.
// The engine has no unit system of its own; the gouge scenes use L0 = 150 um, t0 = 1 s,
// M0 = 1 kg (docs/physics.md), and every dimensional value is in those units.
#pragma once
#include <string>

// In their own namespace: core/units.hpp holds the same quantities as SI conversion factors.
namespace gouge::units::symbol {

inline constexpr const char* kLength = "L0";
inline constexpr const char* kTime = "t0";
inline constexpr const char* kMass = "M0";
inline constexpr const char* kVelocity = "L0/t0";
inline constexpr const char* kAcceleration = "L0/t0^2";
inline constexpr const char* kRate = "1/t0";
inline constexpr const char* kForce = "M0 L0/t0^2";
inline constexpr const char* kTorque = "M0 L0^2/t0^2";
inline constexpr const char* kStress = "M0/(L0 t0^2)";
inline constexpr const char* kStiffness = "M0/t0^2";  // force per length
inline constexpr const char* kDensity = "M0/L0^3";
inline constexpr const char* kEnergy = "M0 L0^2/t0^2";
inline constexpr const char* kMomentum = "M0 L0/t0";
inline constexpr const char* kAngularMomentum = "M0 L0^2/t0";

}  // namespace gouge::units::symbol

namespace gouge {

// The unit of a configuration key ("drive.velocity" -> "L0/t0"); "" for a dimensionless or
// non-numeric key. Keys are listed in units.cpp.
std::string unit_of_key(const std::string& key);
// The unit of a time-series column is declared with the column (SeriesColumn,
// lib/analysis/series.hpp), by the code that computes it.

}  // namespace gouge
