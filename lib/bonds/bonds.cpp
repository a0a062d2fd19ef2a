#include "bonds/bonds.hpp"

#include <algorithm>

namespace gouge {

void BondTable::add(Index a, Index b, const Vec3& rest_vector, double normal_stiffness,
                    double shear_stiffness) {
  i.push_back(a);
  j.push_back(b);
  rest.push_back(rest_vector);
  kn.push_back(normal_stiffness);
  ks.push_back(shear_stiffness);
}

void BondTable::index_partners(std::size_t particle_count) {
  partner_start_.assign(particle_count + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    ++partner_start_[i[k] + 1];
    ++partner_start_[j[k] + 1];
  }
  for (std::size_t n = 0; n < particle_count; ++n) partner_start_[n + 1] += partner_start_[n];
  partners_.resize(2 * size());
  std::vector<Index> fill(partner_start_.begin(), partner_start_.end() - 1);
  for (std::size_t k = 0; k < size(); ++k) {
    partners_[fill[i[k]]++] = j[k];
    partners_[fill[j[k]]++] = i[k];
  }
  for (std::size_t n = 0; n < particle_count; ++n)
    std::sort(partners_.begin() + partner_start_[n], partners_.begin() + partner_start_[n + 1]);
}

bool BondTable::bonded(Index a, Index b) const {
  if (partner_start_.empty()) return false;
  return std::binary_search(partners_.begin() + partner_start_[a],
                            partners_.begin() + partner_start_[a + 1], b);
}

// Energy of bond k, with d = x_b - x_a, s = |d| - |rest| and ref_c = q_c rest (the rest
// vector carried by particle c's orientation):
//   E = (kn - ks)/2 s^2 + ks/4 (|d - ref_a|^2 + |d - ref_b|^2).
// For small deformations this is kn along the bond and ks across it. Each term is unchanged
// by a rigid rotation of the pair, and forces and torques are its exact derivatives, so
// energy and angular momentum are conserved even when a and b turn differently.
inline BondTable::Load BondTable::load(std::size_t k, const Particles& p, const Box& box) const {
  const Index a = i[k], b = j[k];
  const Vec3 d = box.min_image(p.position[b] - p.position[a]);
  const double len = d.norm();
  const double stretch = len - rest_length_[k];
  const double central = kn[k] - ks[k];
  Load out;
  out.force_on_a = (central * stretch / len) * d;  // toward b when stretched
  Vec3* torque[2] = {&out.torque_on_a, &out.torque_on_b};
  int end = 0;
  for (const Index c : {a, b}) {
    const Quat& q = p.orientation[c];
    const Vec3 ref = q.w() == 1.0 ? rest[k] : Vec3(q * rest[k]);  // block spheres never turn
    out.force_on_a += 0.5 * ks[k] * (d - ref);
    *torque[end++] = 0.5 * ks[k] * ref.cross(d);
  }
  return out;
}

inline void BondTable::add_load(Particles& p, std::size_t k, const Load& l) const {
  const Index a = i[k], b = j[k];
  p.torque[a] += l.torque_on_a;
  p.torque[b] += l.torque_on_b;
  p.force[a] += l.force_on_a;
  p.force[b] -= l.force_on_a;
}

// load() for W bonds at a time, spelled out operation by operation in the scalar code's order
// (no FMA), for bonds whose spheres both have the identity orientation (ref = rest); a group
// with a turned sphere goes through load(). Each of the active bonds [begin, end) goes to
// use(n_k, load) in ascending order, so the result has the scalar bits.
template <class L, class Use>
void BondTable::loads_in_lanes(const Particles& p, const Box& box, std::size_t begin, std::size_t end,
                               const Use& use) const {
  using R = typename L::Real;
  constexpr int W = L::width;
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Quat) == 4 * sizeof(double),
                "the lanes gather Vec3 and Quat arrays as doubles");
  const double* x = reinterpret_cast<const double*>(p.position.data());
  const double* q = reinterpret_cast<const double*>(p.orientation.data());  // x, y, z, w
  const auto k = [](double v) { return L::broadcast(v); };
  alignas(64) double f[3][W], ta[3][W], tb[3][W];
  alignas(64) std::int32_t consecutive[W];  // offsets of W consecutive records
  for (int l = 0; l < W; ++l) consecutive[l] = l;
  const std::size_t n = end;
  std::size_t first = begin;
  for (; first + W <= n; first += W) {
    // The active bonds' own copies, in active order: loads where the bond's arrays would take gathers.
    const ActiveBond* bonds = active_bond_.data() + first;
    const std::int32_t* ids_a = active_a_.data() + first;
    const std::int32_t* ids_b = active_b_.data() + first;
    const R one = k(1.0);
    if (L::any(L::gather(q, ids_a, 4, 3) != one) || L::any(L::gather(q, ids_b, 4, 3) != one)) {
      for (int l = 0; l < W; ++l) use(first + l, load(active_[first + l], p, box));
      continue;
    }
    R xa[3], xb[3], r[4], stiffness[4];
    L::load_records(x, ids_a, 3, xa, 3);
    L::load_records(x, ids_b, 3, xb, 3);
    L::load_records(reinterpret_cast<const double*>(bonds), consecutive, 8, r, 4);  // rest x, y, z, |rest|
    L::load_records(reinterpret_cast<const double*>(bonds) + 4, consecutive, 8, stiffness, 4);  // kn, ks
    R d[3];
    for (int a = 0; a < 3; ++a) {
      d[a] = xb[a] - xa[a];
      if (box.periodic[a]) d[a] = lanes::min_image<L>(d[a], box.edges[a]);
    }
    const R len = L::sqrt((d[0] * d[0] + d[1] * d[1]) + d[2] * d[2]);
    const R stretch = len - r[3];
    const R kn_b = stiffness[0], ks_b = stiffness[1];
    const R radial = (kn_b - ks_b) * stretch / len;
    const R shear = k(0.5) * ks_b;
    const R torque[3] = {shear * (r[1] * d[2] - r[2] * d[1]), shear * (r[2] * d[0] - r[0] * d[2]),
                         shear * (r[0] * d[1] - r[1] * d[0])};
    for (int a = 0; a < 3; ++a) {
      R fa = radial * d[a];
      fa = fa + shear * (d[a] - r[a]);  // sphere a's reference
      fa = fa + shear * (d[a] - r[a]);  // sphere b's, the same rest vector
      L::store(f[a], fa);
      L::store(ta[a], torque[a]);
      L::store(tb[a], torque[a]);
    }
    for (int l = 0; l < W; ++l) {
      const Load one_bond{Vec3(f[0][l], f[1][l], f[2][l]), Vec3(ta[0][l], ta[1][l], ta[2][l]),
                          Vec3(tb[0][l], tb[1][l], tb[2][l])};
      use(first + l, one_bond);
    }
  }
  for (; first < n; ++first) use(first, load(active_[first], p, box));
}

void BondTable::accumulate(Particles& p, const Box& box, SimdPath path) const {
  const auto add = [&](std::size_t n_k, const Load& l) { add_load(p, active_[n_k], l); };
#ifdef __AVX512F__
  if (path == SimdPath::avx512) return loads_in_lanes<lanes::Avx512>(p, box, 0, active_.size(), add);
#endif
#ifdef __AVX2__
  if (path == SimdPath::avx2) return loads_in_lanes<lanes::Avx2>(p, box, 0, active_.size(), add);
#endif
  (void)path;
  for (std::size_t n_k = 0; n_k < active_.size(); ++n_k) add(n_k, load(active_[n_k], p, box));
}

void BondTable::compute_loads(const Particles& p, const Box& box, int member, int team, SimdPath path) const {
  const std::size_t n = active_.size();
  const std::size_t begin = n * member / team, end = n * (member + 1) / team;
  const auto keep = [&](std::size_t n_k, const Load& l) {
    force_buffer_[n_k] = l.force_on_a;
    torque_buffer_[2 * n_k] = l.torque_on_a;
    torque_buffer_[2 * n_k + 1] = l.torque_on_b;
  };
#ifdef __AVX512F__
  if (path == SimdPath::avx512) return loads_in_lanes<lanes::Avx512>(p, box, begin, end, keep);
#endif
#ifdef __AVX2__
  if (path == SimdPath::avx2) return loads_in_lanes<lanes::Avx2>(p, box, begin, end, keep);
#endif
  (void)path;
  for (std::size_t n_k = begin; n_k < end; ++n_k) keep(n_k, load(active_[n_k], p, box));
}

void BondTable::add_loads(Particles& p, Index a, Index b) const {
  if (active_.empty()) return;  // a scene without bonds walks no rows (1 % of a 2-thread dense step)
  for (Index x = a; x < b; ++x) {
    for (Index r = particle_bond_start_[x]; r < particle_bond_start_[x + 1]; ++r) {
      const std::uint32_t n_k = particle_bonds_[r];
      if (i[active_[n_k]] == x) {
        p.torque[x] += torque_buffer_[2 * n_k];
        p.force[x] += force_buffer_[n_k];
      } else {
        p.torque[x] += torque_buffer_[2 * n_k + 1];
        p.force[x] -= force_buffer_[n_k];
      }
    }
  }
}

double BondTable::energy(const Particles& p, const Box& box) const {
  double e = 0.0;
  for (std::size_t k = 0; k < size(); ++k) {
    const Vec3 d = box.min_image(p.position[j[k]] - p.position[i[k]]);
    const double stretch = d.norm() - rest[k].norm();
    e += 0.5 * (kn[k] - ks[k]) * stretch * stretch;
    for (const Index c : {i[k], j[k]}) e += 0.25 * ks[k] * (d - p.orientation[c] * rest[k]).squaredNorm();
  }
  return e;
}

void BondTable::select_active(const Particles& p) {
  rest_length_.resize(size());
  for (std::size_t k = 0; k < size(); ++k) rest_length_[k] = rest[k].norm();
  active_.clear();
  for (std::size_t k = 0; k < size(); ++k)
    if (!(p.is_kinematic(i[k]) && p.is_kinematic(j[k]))) active_.push_back(static_cast<std::uint32_t>(k));
  // Per particle, its active bonds in ascending order (the serial order of additions).
  particle_bond_start_.assign(p.size() + 1, 0);
  for (std::uint32_t k : active_) {
    ++particle_bond_start_[i[k] + 1];
    ++particle_bond_start_[j[k] + 1];
  }
  for (std::size_t x = 0; x < p.size(); ++x) particle_bond_start_[x + 1] += particle_bond_start_[x];
  particle_bonds_.resize(2 * active_.size());
  std::vector<Index> fill(particle_bond_start_.begin(), particle_bond_start_.end() - 1);
  for (std::uint32_t n_k = 0; n_k < active_.size(); ++n_k) {
    particle_bonds_[fill[i[active_[n_k]]]++] = n_k;
    particle_bonds_[fill[j[active_[n_k]]]++] = n_k;
  }
  active_a_.resize(active_.size());
  active_b_.resize(active_.size());
  active_bond_.resize(active_.size());
  for (std::size_t n_k = 0; n_k < active_.size(); ++n_k) {
    const std::uint32_t k = active_[n_k];
    active_a_[n_k] = i[k];
    active_b_[n_k] = j[k];
    active_bond_[n_k] = {rest[k][0], rest[k][1], rest[k][2], rest_length_[k], kn[k], ks[k], 0.0, 0.0};
  }
  force_buffer_.resize(active_.size());
  torque_buffer_.resize(2 * active_.size());
}

void BondTable::remap(const std::vector<Index>& new_of_old) {
  for (auto& a : i) a = new_of_old[a];
  for (auto& b : j) b = new_of_old[b];
  index_partners(new_of_old.size());
}

}  // namespace gouge
