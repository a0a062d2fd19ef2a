#include "analysis/vibration_strain.hpp"

#include "config/schema.hpp"
#include "core/error.hpp"
#include "io/h5.hpp"
#include "io/provenance.hpp"

namespace gouge {

LayerElasticity read_layer_elasticity(const std::string& path, const std::string& checkpoint_sha256) {
  const h5::File f = h5::File::open_read(path);
  LayerElasticity e;
  e.bulk_modulus = h5::attr_double(f, "/", "bulk_modulus");
  e.density = h5::attr_double(f, "/", "density");
  if (!(e.bulk_modulus > 0) || !(e.density > 0))
    throw Error(path + ": bulk modulus and density must be positive (" + format_double(e.bulk_modulus) + ", " +
                format_double(e.density) + ")");
  if (!checkpoint_sha256.empty() && h5::exists(f, "/gouge/provenance")) {
    const Provenance p = Provenance::read(f);
    if (!p.parents.empty() && p.parents.front().sha256 != checkpoint_sha256)
      throw UsageError(path + ": measured on another checkpoint (" + p.parents.front().path + ")");
  }
  return e;
}

}  // namespace gouge
