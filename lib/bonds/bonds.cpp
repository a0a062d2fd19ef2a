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

void BondTable::accumulate(Particles& p, const Box& box, int threads) const {
  const bool parallel = threads > 1;
  // Energy of bond k, with d = x_b - x_a, s = |d| - |rest| and ref_c = q_c rest (the rest
  // vector carried by particle c's orientation):
  //   E = (kn - ks)/2 s^2 + ks/4 (|d - ref_a|^2 + |d - ref_b|^2).
  // For small deformations this is kn along the bond and ks across it. Each term is unchanged
  // by a rigid rotation of the pair, and forces and torques are its exact derivatives, so
  // energy and angular momentum are conserved even when a and b turn differently.
  // Serially each bond adds into its two particles; in parallel the bonds fill buffers that
  // each particle then sums over its bonds in the same (ascending) order: identical results.
  const std::size_t n = active_.size();
  const Index np = static_cast<Index>(particle_bond_start_.size()) - 1;
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
  for (std::size_t n_k = 0; n_k < n; ++n_k) {
    const std::size_t k = active_[n_k];
    const Index a = i[k], b = j[k];
    const Vec3 d = box.min_image(p.position[b] - p.position[a]);
    const double len = d.norm();
    const double stretch = len - rest[k].norm();
    const double central = kn[k] - ks[k];
    Vec3 f = (central * stretch / len) * d;  // on a, toward b when stretched
    Vec3 torque[2];
    int end = 0;
    for (const Index c : {a, b}) {
      const Quat& q = p.orientation[c];
      const Vec3 ref = q.w() == 1.0 ? rest[k] : Vec3(q * rest[k]);  // block spheres never turn
      f += 0.5 * ks[k] * (d - ref);
      torque[end++] = 0.5 * ks[k] * ref.cross(d);
    }
    if (parallel) {
      force_buffer_[n_k] = f;
      torque_buffer_[2 * n_k] = torque[0];
      torque_buffer_[2 * n_k + 1] = torque[1];
    } else {
      p.torque[a] += torque[0];
      p.torque[b] += torque[1];
      p.force[a] += f;
      p.force[b] -= f;
    }
  }
  if (!parallel) return;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index x = 0; x < np; ++x) {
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
  force_buffer_.resize(active_.size());
  torque_buffer_.resize(2 * active_.size());
}

void BondTable::remap(const std::vector<Index>& new_of_old) {
  for (auto& a : i) a = new_of_old[a];
  for (auto& b : j) b = new_of_old[b];
  index_partners(new_of_old.size());
}

}  // namespace gouge
