#include "io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <utility>

#include "config/units.hpp"
#include "core/error.hpp"
#include "io/file_kind.hpp"
#include "io/history_fields.hpp"
#include "io/temporary_file.hpp"
#include "io/xdmf.hpp"

namespace gouge {

namespace {

const std::string kParticles = "/particles/all";

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int a = 0; a < 3; ++a) out[3 * k + a] = v[k][a];
  return out;
}

// The H5MD clock of a time-dependent element holding one frame (time in t0).
void write_frame_clock(const h5::File& f, const std::string& g, const State& s) {
  h5::write(f, g + "/step", std::vector<std::int64_t>{s.step}, {{1}});
  h5::write(f, g + "/time", std::vector<double>{s.time}, {{1}});
  h5::set_unit(f, g + "/time", units::symbol::kTime);
}

// An H5MD time-dependent element holding one frame; `unit` is H5MD's attribute on the value
// dataset ("1" for dimensionless data such as the orientation).
void write_element(const h5::File& f, const std::string& name, const std::vector<double>& value,
                   hsize_t width, const State& s, const char* unit) {
  const std::string g = kParticles + "/" + name;
  const hsize_t n = s.particles.size();
  h5::write(f, g + "/value", value, {{1, n, width}});
  h5::set_unit(f, g + "/value", unit);
  write_frame_clock(f, g, s);
}

}  // namespace

void TimeStepRecord::write(const h5::File& f) const {
  h5::create_group(f, "/gouge/state");
  h5::set_attr(f, "/gouge/state", "dt", dt);
}

void write_h5md_header(const h5::File& f, const Provenance& provenance) {
  h5::create_group(f, "/h5md");
  h5::set_attr(f, "/h5md", "version", std::vector<std::int32_t>{1, 1});
  h5::create_group(f, "/h5md/author");
  h5::set_attr(f, "/h5md/author", "name", std::string("gouge-dem user"));
  h5::create_group(f, "/h5md/creator");
  h5::set_attr(f, "/h5md/creator", "name", std::string("gouge-dem ") + provenance.tool);
  h5::set_attr(f, "/h5md/creator", "version", provenance.version);
  h5::create_group(f, "/h5md/modules/gouge");
  h5::set_attr(f, "/h5md/modules/gouge", "version", std::string(kSchemaVersion));
}

// Declared in io/history_fields.hpp, whose reader uses them too.
void require_finite(const h5::File& f, const std::string& path, const std::vector<double>& v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw Error(f.path() + ": " + path + " holds a non-finite value (NaN or Inf) at element " + std::to_string(k));
}

// A 0/1 flag per row; any other value is a damaged or mistaken file, not "true".
void require_flags(const h5::File& f, const std::string& path, const std::vector<std::int64_t>& v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] != 0 && v[k] != 1)
      throw Error(f.path() + ": " + path + " holds " + std::to_string(v[k]) + " at element " + std::to_string(k) +
                  " (a flag is 0 or 1)");
}

namespace {

void write_state(const h5::File& f, const State& s, const std::map<std::string, std::string>& parameters,
                 const Provenance& provenance) {
  const Particles& p = s.particles;
  const hsize_t n = p.size();
  write_h5md_header(f, provenance);

  h5::create_group(f, kParticles + "/box");
  h5::set_attr(f, kParticles + "/box", "dimension", std::int64_t{3});
  std::vector<std::string> boundary;
  for (bool per : s.box.periodic) boundary.push_back(per ? "periodic" : "none");
  h5::set_attr(f, kParticles + "/box", "boundary", boundary);
  // The box as a time-dependent element holding the edge matrix diag(L_x, L_y, L_z): H5MD's
  // triclinic form of a cuboid, which MDAnalysis's H5MD reader needs (a fixed edge vector
  // gives it no box). read_state takes both forms.
  std::vector<double> edge_matrix(9, 0.0);
  for (int a = 0; a < 3; ++a) edge_matrix[4 * a] = s.box.edges[a];
  h5::write(f, kParticles + "/box/edges/value", edge_matrix, {{1, 3, 3}});
  h5::set_unit(f, kParticles + "/box/edges/value", units::symbol::kLength);
  write_frame_clock(f, kParticles + "/box/edges", s);


  write_element(f, "position", flatten(p.position), 3, s, units::symbol::kLength);
  write_element(f, "velocity", flatten(p.velocity), 3, s, units::symbol::kVelocity);
  write_element(f, "force", flatten(p.force), 3, s, units::symbol::kForce);
  write_element(f, "angular_velocity", flatten(p.angular_velocity), 3, s, units::symbol::kRate);
  write_element(f, "torque", flatten(p.torque), 3, s, units::symbol::kTorque);
  std::vector<double> q(4 * n), image(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    q[4 * k] = p.orientation[k].w();
    q[4 * k + 1] = p.orientation[k].x();
    q[4 * k + 2] = p.orientation[k].y();
    q[4 * k + 3] = p.orientation[k].z();
    for (int a = 0; a < 3; ++a) image[3 * k + a] = p.image[k][a];
  }
  write_element(f, "orientation", q, 4, s, "1");
  h5::write(f, kParticles + "/image/value", std::vector<std::int64_t>(image.begin(), image.end()), {{1, n, 3}});
  h5::set_unit(f, kParticles + "/image/value", "1");  // periodic images: box lengths crossed
  write_frame_clock(f, kParticles + "/image", s);
  h5::write(f, kParticles + "/id", std::vector<std::int64_t>(p.id.begin(), p.id.end()), {{n}});
  h5::write(f, kParticles + "/mass", p.mass, {{n}});
  h5::set_unit(f, kParticles + "/mass", units::symbol::kMass);
  h5::write(f, kParticles + "/radius", p.radius, {{n}});
  h5::set_unit(f, kParticles + "/radius", units::symbol::kLength);
  h5::write(f, kParticles + "/group", std::vector<std::int32_t>(p.group.begin(), p.group.end()), {{n}});
  h5::set_attr(f, kParticles + "/group", "names", p.group_names);
  std::vector<std::int8_t> kin(n), fixed(n), bond_only(n);
  for (std::size_t k = 0; k < n; ++k) {
    kin[k] = (p.flags[k] & kKinematic) ? 1 : 0;
    fixed[k] = (p.flags[k] & kFixedOrientation) ? 1 : 0;
    bond_only[k] = (p.flags[k] & kBondOnly) ? 1 : 0;
  }
  h5::write(f, kParticles + "/kinematic", kin, {{n}});
  h5::write(f, kParticles + "/fixed_orientation", fixed, {{n}});
  h5::write(f, kParticles + "/bond_only", bond_only, {{n}});

  const hsize_t m = s.bonds.size();
  std::vector<std::int64_t> bond_ids(2 * m);
  for (std::size_t k = 0; k < m; ++k) {
    bond_ids[2 * k] = p.id[s.bonds.i[k]];
    bond_ids[2 * k + 1] = p.id[s.bonds.j[k]];
  }
  h5::write(f, "/connectivity/bonds", bond_ids, {{m, 2}});
  h5::set_attr(f, "/connectivity/bonds", "particles_group", kParticles);
  h5::write(f, "/gouge/bonds/rest_vector", flatten(s.bonds.rest), {{m, 3}});
  h5::write(f, "/gouge/bonds/normal_stiffness", s.bonds.kn, {{m}});
  h5::write(f, "/gouge/bonds/shear_stiffness", s.bonds.ks, {{m}});

  // Each contact's key, then the law's history fields (io/history_fields.hpp).
  const hsize_t c = s.contacts.size();
  std::vector<std::int64_t> pair_ids(2 * c);
  std::vector<ContactHistory> history(c);
  for (std::size_t k = 0; k < c; ++k) {
    pair_ids[2 * k] = s.contacts[k].a;
    pair_ids[2 * k + 1] = s.contacts[k].b;
    history[k] = s.contacts[k].history;
  }
  h5::write(f, "/gouge/contacts/ids", pair_ids, {{c, 2}});
  write_history(f, "/gouge/contacts", history);

  const hsize_t wc = s.wall_contacts.size();
  std::vector<std::int32_t> wall_index(wc);
  std::vector<std::int64_t> wall_particle(wc);
  std::vector<ContactHistory> wall_history(wc);
  for (std::size_t k = 0; k < wc; ++k) {
    wall_index[k] = s.wall_contacts[k].wall;
    wall_particle[k] = s.wall_contacts[k].particle;
    wall_history[k] = s.wall_contacts[k].history;
  }
  h5::write(f, "/gouge/wall_contacts/wall", wall_index, {{wc}});
  h5::write(f, "/gouge/wall_contacts/particle_id", wall_particle, {{wc}});
  write_history(f, "/gouge/wall_contacts", wall_history);

  const hsize_t w = s.walls.size();
  std::vector<Vec3> point, normal, velocity;
  std::vector<std::string> names;
  for (const auto& wall : s.walls) {
    point.push_back(wall.point);
    normal.push_back(wall.normal);
    velocity.push_back(wall.velocity);
    names.push_back(wall.name);
  }
  h5::write(f, "/gouge/walls/point", flatten(point), {{w, 3}});
  h5::write(f, "/gouge/walls/normal", flatten(normal), {{w, 3}});
  h5::write(f, "/gouge/walls/velocity", flatten(velocity), {{w, 3}});
  h5::set_attr(f, "/gouge/walls", "names", names);

  h5::create_group(f, "/gouge/state");
  h5::set_attr(f, "/gouge/state", "step", std::int64_t{s.step});
  h5::set_attr(f, "/gouge/state", "time", s.time);
  h5::set_attr(f, "/gouge/state", "forces_valid", std::int64_t{s.forces_valid ? 1 : 0});

  using namespace units::symbol;
  const std::pair<const char*, const char*> extension_units[] = {
      {"/gouge/bonds/rest_vector", kLength},      {"/gouge/bonds/normal_stiffness", kStiffness},
      {"/gouge/bonds/shear_stiffness", kStiffness}, {"/gouge/walls/point", kLength},
      {"/gouge/walls/velocity", kVelocity}};
  for (const auto& [path, unit] : extension_units) h5::set_unit(f, path, unit);

  h5::create_group(f, "/parameters");
  for (const auto& [key, value] : parameters) h5::set_attr(f, "/parameters", key, value);
  provenance.write(f);
}


// Last frame of an H5MD time-dependent element (or a plain (N, width) dataset).
std::vector<double> read_frame(const h5::File& f, const std::string& name, hsize_t n, hsize_t width) {
  const std::string g = kParticles + "/" + name;
  std::vector<double> all;
  std::string path = g + "/value";
  if (h5::exists(f, path)) {
    all = h5::read_doubles(f, path, {0, n, width});
    const std::size_t frame = n * width;
    if (all.size() < frame) throw Error(f.path() + ": " + path + " holds no frame");
    all.erase(all.begin(), all.end() - frame);
  } else {
    path = g;
    all = h5::read_doubles(f, path, {n, width});
  }
  require_finite(f, path, all);
  return all;
}

bool has_element(const h5::File& f, const std::string& name) { return h5::exists(f, kParticles + "/" + name); }

std::vector<Vec3> to_vec3(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
  return out;
}


std::vector<std::int64_t> read_flag(const h5::File& f, const std::string& name, hsize_t n) {
  const std::string path = kParticles + "/" + name;
  if (!h5::exists(f, path)) return std::vector<std::int64_t>(n, 0);
  auto v = h5::read_ints(f, path, {n});
  require_flags(f, path, v);
  return v;
}

// box/edges: the fixed vector (L_x, L_y, L_z) of H5MD 1.1 (hand-written scenes, files of
// earlier versions), or a time-dependent element whose last frame is the 3 x 3 edge matrix;
// that must be diagonal, as the engine's box is a cuboid.
std::vector<double> read_box_edges(const h5::File& f) {
  const std::string path = kParticles + "/box/edges";
  if (!h5::exists(f, path + "/value")) {
    auto v = h5::read_doubles(f, path, {3});
    require_finite(f, path, v);
    return v;
  }
  auto m = h5::read_doubles(f, path + "/value", {0, 3, 3});
  if (m.size() < 9) throw Error(f.path() + ": " + path + "/value holds no frame");
  m.erase(m.begin(), m.end() - 9);
  require_finite(f, path + "/value", m);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b && m[3 * a + b] != 0.0)
        throw Error(f.path() + ": " + path + "/value is not a diagonal matrix (only cuboid boxes are supported)");
  return {m[0], m[4], m[8]};
}

State read_state(const h5::File& f) {
  // Another of the tools' files (a series given as --in is an easy slip): say which.
  if (!h5::exists(f, "/particles"))
    if (const FileKind kind = file_kind(f); kind != FileKind::unknown)
      throw Error(f.path() + ": " + kind_description(kind) + ", not a checkpoint");
  if (!h5::exists(f, "/h5md")) throw Error(f.path() + ": not an H5MD file (no /h5md group)");
  if (!h5::has_attr(f, "/h5md/modules/gouge", "version"))
    throw Error(f.path() + ": missing /h5md/modules/gouge@version (not a gouge-dem scene)");
  const std::string version = h5::attr_text(f, "/h5md/modules/gouge", "version");
  if (version != kSchemaVersion)
    throw Error(f.path() + ": schema version " + version + " is not supported (this build reads " +
                kSchemaVersion + ")");
  if (!h5::exists(f, kParticles + "/position")) throw Error(f.path() + ": missing dataset " + kParticles + "/position");

  State s;
  const std::string pos_path = h5::exists(f, kParticles + "/position/value") ? kParticles + "/position/value"
                                                                              : kParticles + "/position";
  const h5::Shape pos_shape = h5::shape_of(f, pos_path);
  if (pos_shape.dims.size() < 2)
    throw Error(f.path() + ": " + pos_path + " must have shape (frames, N, 3) or (N, 3)");
  const hsize_t n = pos_shape.dims[pos_shape.dims.size() - 2];
  if (n == 0) throw Error(f.path() + ": the scene holds no particles");
  // Positions first: reading them checks that the file really holds n particles, before n
  // sizes every per-particle array (a damaged shape can claim billions).
  std::vector<Vec3> position = to_vec3(read_frame(f, "position", n, 3));
  Particles& p = s.particles;
  p.resize(n);

  const std::vector<double> box_edges = read_box_edges(f);
  for (int a = 0; a < 3; ++a) {
    if (!(box_edges[a] > 0.0)) throw Error(f.path() + ": box edges must be positive");
    s.box.edges[a] = box_edges[a];
  }
  auto boundary = h5::attr_strings(f, kParticles + "/box", "boundary");
  if (boundary.size() != 3) throw Error(f.path() + ": box@boundary must hold three entries");
  for (int a = 0; a < 3; ++a) {
    if (boundary[a] != "periodic" && boundary[a] != "none")
      throw Error(f.path() + ": box@boundary entry '" + boundary[a] + "' is neither 'periodic' nor 'none'");
    s.box.periodic[a] = boundary[a] == "periodic";
  }

  p.position = std::move(position);
  if (has_element(f, "velocity")) p.velocity = to_vec3(read_frame(f, "velocity", n, 3));
  if (has_element(f, "angular_velocity")) p.angular_velocity = to_vec3(read_frame(f, "angular_velocity", n, 3));
  s.forces_valid = has_element(f, "force") && has_element(f, "torque");
  if (s.forces_valid) {
    p.force = to_vec3(read_frame(f, "force", n, 3));
    p.torque = to_vec3(read_frame(f, "torque", n, 3));
  }
  if (has_element(f, "orientation")) {
    auto q = read_frame(f, "orientation", n, 4);
    for (std::size_t k = 0; k < n; ++k) {
      Quat quat(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
      if (std::abs(quat.norm() - 1.0) > 1e-6)
        throw Error(f.path() + ": orientation of particle " + std::to_string(k) + " is not a unit quaternion");
      p.orientation[k] = quat;
    }
  }
  if (has_element(f, "image")) {
    auto img = read_frame(f, "image", n, 3);
    for (std::size_t k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) {
        // Converting a double outside the int range is undefined: refuse it first.
        const double v = img[3 * k + a];
        if (!(std::abs(v) <= std::numeric_limits<int>::max()))
          throw Error(f.path() + ": periodic image count " + format_double(v) + " of particle " + std::to_string(k) +
                      " is out of range");
        p.image[k][a] = static_cast<int>(v);
      }
  }

  if (h5::exists(f, kParticles + "/id")) {
    auto ids = h5::read_ints(f, kParticles + "/id", {n});
    std::set<std::int64_t> seen;
    for (std::size_t k = 0; k < n; ++k) {
      if (!seen.insert(ids[k]).second)
        throw Error(f.path() + ": particle id " + std::to_string(ids[k]) + " appears twice");
      p.id[k] = ids[k];
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) p.id[k] = static_cast<ParticleId>(k);
  }
  p.radius = h5::read_doubles(f, kParticles + "/radius", {n});
  p.mass = h5::read_doubles(f, kParticles + "/mass", {n});
  for (std::size_t k = 0; k < n; ++k) {
    if (!(std::isfinite(p.radius[k]) && p.radius[k] > 0.0))
      throw Error(f.path() + ": particle id " + std::to_string(p.id[k]) + " has radius " +
                  format_double(p.radius[k]) + " (must be positive and finite)");
    if (!(std::isfinite(p.mass[k]) && p.mass[k] > 0.0))
      throw Error(f.path() + ": particle id " + std::to_string(p.id[k]) + " has mass " +
                  format_double(p.mass[k]) + " (must be positive and finite)");
    p.inertia[k] = sphere_inertia(p.mass[k], p.radius[k]);
  }
  if (h5::exists(f, kParticles + "/group")) {
    auto groups = h5::read_ints(f, kParticles + "/group", {n});
    p.group_names = h5::has_attr(f, kParticles + "/group", "names")
                        ? h5::attr_strings(f, kParticles + "/group", "names")
                        : std::vector<std::string>{};
    if (p.group_names.empty()) throw Error(f.path() + ": " + kParticles + "/group needs a 'names' attribute");
    std::set<std::string> unique(p.group_names.begin(), p.group_names.end());
    if (unique.size() != p.group_names.size()) throw Error(f.path() + ": group names repeat");
    for (std::size_t k = 0; k < n; ++k) {
      if (groups[k] < 0 || groups[k] >= static_cast<std::int64_t>(p.group_names.size()))
        throw Error(f.path() + ": particle id " + std::to_string(p.id[k]) + " has group index " +
                    std::to_string(groups[k]) + " outside the names list");
      p.group[k] = static_cast<int>(groups[k]);
    }
  } else {
    p.group_names = {"all"};
  }
  auto kin = read_flag(f, "kinematic", n), fixed = read_flag(f, "fixed_orientation", n),
       bond_only = read_flag(f, "bond_only", n);
  for (std::size_t k = 0; k < n; ++k)
    p.flags[k] = (kin[k] ? kKinematic : 0) | (fixed[k] ? kFixedOrientation : 0) | (bond_only[k] ? kBondOnly : 0);

  std::map<ParticleId, Index> index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[p.id[k]] = static_cast<Index>(k);
  auto lookup = [&](std::int64_t id, const std::string& where) {
    auto it = index_of.find(id);
    if (it == index_of.end())
      throw Error(f.path() + ": " + where + " refers to particle id " + std::to_string(id) + ", which does not exist");
    return it->second;
  };

  if (h5::exists(f, "/connectivity/bonds")) {
    auto ids = h5::read_ints(f, "/connectivity/bonds", {0, 2});
    const hsize_t m = ids.size() / 2;
    auto rest = h5::read_doubles(f, "/gouge/bonds/rest_vector", {m, 3});
    auto kn = h5::read_doubles(f, "/gouge/bonds/normal_stiffness", {m});
    auto ks = h5::read_doubles(f, "/gouge/bonds/shear_stiffness", {m});
    require_finite(f, "/gouge/bonds/rest_vector", rest);
    for (std::size_t k = 0; k < m; ++k) {
      const Index a = lookup(ids[2 * k], "/connectivity/bonds"), b = lookup(ids[2 * k + 1], "/connectivity/bonds");
      if (a == b) throw Error(f.path() + ": a bond joins particle id " + std::to_string(ids[2 * k]) + " to itself");
      if (!(std::isfinite(kn[k]) && kn[k] >= 0.0 && std::isfinite(ks[k]) && ks[k] >= 0.0))
        throw Error(f.path() + ": bond " + std::to_string(k) + " has a negative or non-finite stiffness");
      s.bonds.add(a, b, Vec3(rest[3 * k], rest[3 * k + 1], rest[3 * k + 2]), kn[k], ks[k]);
    }
  }

  if (h5::exists(f, "/gouge/contacts/ids")) {
    auto ids = h5::read_ints(f, "/gouge/contacts/ids", {0, 2});
    const hsize_t c = ids.size() / 2;
    const auto history = read_history<ContactHistory>(f, "/gouge/contacts", c);
    std::set<std::pair<std::int64_t, std::int64_t>> pairs;
    for (std::size_t k = 0; k < c; ++k) {
      lookup(ids[2 * k], "/gouge/contacts/ids");
      lookup(ids[2 * k + 1], "/gouge/contacts/ids");
      if (!pairs.insert(std::minmax(ids[2 * k], ids[2 * k + 1])).second)
        throw Error(f.path() + ": /gouge/contacts/ids lists the pair " + std::to_string(ids[2 * k]) + ", " +
                    std::to_string(ids[2 * k + 1]) + " twice (row " + std::to_string(k) + ")");
      s.contacts.push_back({ids[2 * k], ids[2 * k + 1], history[k]});
    }
  }

  if (h5::exists(f, "/gouge/walls/point")) {
    auto point = h5::read_doubles(f, "/gouge/walls/point", {0, 3});
    const hsize_t w = point.size() / 3;
    auto normal = h5::read_doubles(f, "/gouge/walls/normal", {w, 3});
    auto velocity = h5::read_doubles(f, "/gouge/walls/velocity", {w, 3});
    require_finite(f, "/gouge/walls/point", point);
    require_finite(f, "/gouge/walls/normal", normal);
    require_finite(f, "/gouge/walls/velocity", velocity);
    std::vector<std::string> names;
    if (h5::has_attr(f, "/gouge/walls", "names")) names = h5::attr_strings(f, "/gouge/walls", "names");
    for (std::size_t k = 0; k < w; ++k) {
      PlaneWall wall;
      wall.name = k < names.size() ? names[k] : "wall" + std::to_string(k);
      wall.point = Vec3(point[3 * k], point[3 * k + 1], point[3 * k + 2]);
      wall.normal = Vec3(normal[3 * k], normal[3 * k + 1], normal[3 * k + 2]);
      wall.velocity = Vec3(velocity[3 * k], velocity[3 * k + 1], velocity[3 * k + 2]);
      const double len = wall.normal.norm();
      if (!(len > 0.0)) throw Error(f.path() + ": wall '" + wall.name + "' has a zero normal");
      wall.normal /= len;
      s.walls.push_back(wall);
    }
  }
  if (h5::exists(f, "/gouge/wall_contacts/wall")) {
    auto wall = h5::read_ints(f, "/gouge/wall_contacts/wall", {0});
    const hsize_t c = wall.size();
    auto particle = h5::read_ints(f, "/gouge/wall_contacts/particle_id", {c});
    const auto history = read_history<ContactHistory>(f, "/gouge/wall_contacts", c);
    std::set<std::pair<std::int64_t, std::int64_t>> seen;
    for (std::size_t k = 0; k < c; ++k) {
      if (!seen.insert({wall[k], particle[k]}).second)
        throw Error(f.path() + ": /gouge/wall_contacts lists wall " + std::to_string(wall[k]) + " and particle id " +
                    std::to_string(particle[k]) + " twice (row " + std::to_string(k) + ")");
      if (wall[k] < 0 || wall[k] >= static_cast<std::int64_t>(s.walls.size()))
        throw Error(f.path() + ": wall contact " + std::to_string(k) + " names a wall that does not exist");
      lookup(particle[k], "/gouge/wall_contacts/particle_id");
      s.wall_contacts.push_back({static_cast<int>(wall[k]), particle[k], history[k]});
    }
  }

  if (h5::has_attr(f, "/gouge/state", "step")) {
    s.step = h5::attr_int(f, "/gouge/state", "step");
    s.time = h5::attr_double(f, "/gouge/state", "time");
    if (h5::has_attr(f, "/gouge/state", "forces_valid"))
      s.forces_valid = s.forces_valid && h5::attr_text(f, "/gouge/state", "forces_valid") == "1";
  }
  return s;
}

}  // namespace

std::string h5_image(const std::string& path, const std::function<void(const h5::File&)>& write_body) {
  h5::File f = h5::File::create_in_memory(path);
  write_body(f);
  std::string bytes = f.image();
  f.close();
  return bytes;
}

void write_atomically(const std::string& path, const std::function<void(const h5::File&)>& write_body) {
  PendingOutputs out;
  out.add(path, h5_image(path, write_body));
  out.publish();
}

void write_checkpoint(const std::string& path, const State& state,
                      const std::map<std::string, std::string>& parameters, const Provenance& provenance,
                      const std::vector<const CheckpointPart*>& parts) {
  // The checkpoint and its sidecar appear together or not at all.
  PendingOutputs out;
  add_checkpoint(out, path, state, parameters, provenance, parts);
  out.publish();
}

void add_checkpoint(PendingOutputs& out, const std::string& path, const State& state,
                    const std::map<std::string, std::string>& parameters, const Provenance& provenance,
                    const std::vector<const CheckpointPart*>& parts) {
  out.add(path, h5_image(path, [&](const h5::File& f) {
            write_state(f, state, parameters, provenance);
            for (const auto* part : parts) part->write(f);
          }));
  out.add(xdmf_path_for(path), xdmf_sidecar_text(path, state));
}

LoadedCheckpoint read_checkpoint(const std::string& path, const std::vector<CheckpointPart*>& parts) {
  h5::File f = h5::File::open_read(path);
  LoadedCheckpoint out;
  out.state = read_state(f);
  if (h5::exists(f, "/parameters"))
    for (const auto& name : h5::attr_names(f, "/parameters")) out.parameters[name] = h5::attr_text(f, "/parameters", name);
  if (h5::exists(f, "/gouge/provenance")) out.provenance = Provenance::read(f);
  for (auto* part : parts) part->read(f);
  return out;
}

}  // namespace gouge

namespace gouge {
void read_parts(const std::string& path, const std::vector<CheckpointPart*>& parts) {
  h5::File f = h5::File::open_read(path);
  for (auto* part : parts) part->read(f);
}
}  // namespace gouge
