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
  double energy = 0.0;
  for (std::size_t k = 0; k < size(); ++k) {
    const Index a = i[k], b = j[k];
    const Vec3 d = box.min_image(p.position[b] - p.position[a]);
    Vec3 ref = rest[k];
    if (p.rotates(a) || p.rotates(b)) {
      Quat qa = p.orientation[a], qb = p.orientation[b];
      if (qa.dot(qb) < 0.0) qb.coeffs() = -qb.coeffs();
      Quat mean(qa.coeffs() + qb.coeffs());
      mean.normalize();
      ref = mean * ref;
    }
    const double len = d.norm();
    const Vec3 n = d / len;
    const Vec3 u = d - ref;
    const Vec3 un = n * n.dot(u);
    const Vec3 ut = u - un;
    const Vec3 f = kn[k] * un + ks[k] * ut;  // on a, toward b when stretched
    p.force[a] += f;
    p.force[b] -= f;
    const Vec3 t = 0.5 * d.cross(f);
    p.torque[a] += t;
    p.torque[b] += t;
    energy += 0.5 * (kn[k] * un.squaredNorm() + ks[k] * ut.squaredNorm());
  }
  return energy;
}

void BondTable::remap(const std::vector<Index>& new_of_old) {
  for (auto& a : i) a = new_of_old[a];
  for (auto& b : j) b = new_of_old[b];
  index_partners(new_of_old.size());
}

}  // namespace gouge
