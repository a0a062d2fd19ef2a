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

double BondTable::accumulate(Particles& p, const Box& box) const {
  // Energy of bond k, with d = x_b - x_a, s = |d| - |rest| and ref_c = q_c rest (the rest
  // vector carried by particle c's orientation):
  //   E = (kn - ks)/2 s^2 + ks/4 (|d - ref_a|^2 + |d - ref_b|^2).
  // For small deformations this is kn along the bond and ks across it. Each term is unchanged
  // by a rigid rotation of the pair, and forces and torques are its exact derivatives, so
  // energy and angular momentum are conserved even when a and b turn differently.
  double energy = 0.0;
  const std::size_t n = all_active_ ? size() : active_.size();
  for (std::size_t n_k = 0; n_k < n; ++n_k) {
    const std::size_t k = all_active_ ? n_k : active_[n_k];
    const Index a = i[k], b = j[k];
    const Vec3 d = box.min_image(p.position[b] - p.position[a]);
    const double len = d.norm();
    const double stretch = len - rest[k].norm();
    const double central = kn[k] - ks[k];
    Vec3 f = (central * stretch / len) * d;  // on a, toward b when stretched
    energy += 0.5 * central * stretch * stretch;
    for (const Index c : {a, b}) {
      const Quat& q = p.orientation[c];
      const Vec3 ref = q.w() == 1.0 ? rest[k] : Vec3(q * rest[k]);  // block spheres never turn
      const Vec3 u = d - ref;
      f += 0.5 * ks[k] * u;
      p.torque[c] += 0.5 * ks[k] * ref.cross(d);
      energy += 0.25 * ks[k] * u.squaredNorm();
    }
    p.force[a] += f;
    p.force[b] -= f;
  }
  return energy;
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
  active_.clear();
  for (std::size_t k = 0; k < size(); ++k)
    if (!(p.is_kinematic(i[k]) && p.is_kinematic(j[k]))) active_.push_back(static_cast<std::uint32_t>(k));
  all_active_ = false;
}

void BondTable::remap(const std::vector<Index>& new_of_old) {
  for (auto& a : i) a = new_of_old[a];
  for (auto& b : j) b = new_of_old[b];
  index_partners(new_of_old.size());
}

}  // namespace gouge
