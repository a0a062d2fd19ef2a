// The strain of a boundary vibration as the paper defines it: eps = A / lambda, lambda = c / F,
// c = sqrt(K / rho), with K the bulk modulus and rho the density of the layer at the start of
// the vibration (Ferdowsi et al., section Model setup), read from a probe-modulus result file.
#pragma once
#include <cmath>
#include <string>

namespace gouge {

struct LayerElasticity {
  double bulk_modulus = 0;  // K (stress units)
  double density = 0;       // rho of the gouge layer (mass units / L0^3)
  double sound_speed() const { return std::sqrt(bulk_modulus / density); }
  double wavelength(double frequency) const { return sound_speed() / frequency; }
  double strain(double amplitude, double frequency) const { return amplitude / wavelength(frequency); }
};

// Reads K and rho (root attributes bulk_modulus and density) from a probe-modulus result;
// when `checkpoint_sha256` is given, the result must have been measured on that checkpoint.
LayerElasticity read_layer_elasticity(const std::string& path, const std::string& checkpoint_sha256);

}  // namespace gouge
