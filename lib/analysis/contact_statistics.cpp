#include "analysis/contact_statistics.hpp"

#include <cmath>

#include "core/error.hpp"

namespace gouge {

double exponential_tail_rate(const std::vector<double>& x, double from, long* count) {
  double excess = 0.0;
  long n = 0;
  for (double v : x)
    if (v >= from) {
      excess += v - from;
      ++n;
    }
  if (count) *count = n;
  if (n < 10 || !(excess > 0)) return 0.0;
  return n / excess;
}

ContactStatistics contact_statistics(const std::vector<ContactSample>& contacts,
                                     const std::vector<std::uint8_t>& member,
                                     const ContactStatisticsSettings& settings) {
  if (settings.histogram_bins < 1 || !(settings.histogram_max > 0))
    throw Error("contact statistics: the histogram needs at least one bin and a positive upper end");
  ContactStatistics st;
  const std::size_t n = member.size();
  for (std::uint8_t m : member) st.particles += m != 0;

  // Rattlers: repeatedly drop selected spheres with too few contacts among what remains.
  // Unselected spheres (the blocks) are never rattlers: they are held by their bonds.
  std::vector<int> degree(n, 0);
  for (const ContactSample& c : contacts) {
    if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= n || static_cast<std::size_t>(c.j) >= n)
      throw Error("contact statistics: a contact names a sphere outside the state");
    ++degree[c.i];
    ++degree[c.j];
  }
  std::vector<std::uint8_t> rattler(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i)
      if (member[i] && !rattler[i] && degree[i] < settings.rattler_below) {
        rattler[i] = 1;
        ++st.rattlers;
        changed = true;
        for (const ContactSample& c : contacts) {  // the rattler's partners lose a contact
          if (static_cast<std::size_t>(c.i) == i && !rattler[c.j]) --degree[c.j];
          if (static_cast<std::size_t>(c.j) == i && !rattler[c.i]) --degree[c.i];
        }
      }
  }

  long ends_no_rattlers = 0;
  double sum_fn = 0.0;
  for (const ContactSample& c : contacts) {
    const int ends = (member[c.i] != 0) + (member[c.j] != 0);
    if (!ends) continue;
    ++st.contacts;
    st.ends += ends;
    if (!rattler[c.i] && !rattler[c.j]) ends_no_rattlers += ends;
    sum_fn += c.fn;
    st.sliding += c.sliding;
  }
  if (st.particles) st.coordination = static_cast<double>(st.ends) / st.particles;
  if (st.particles > st.rattlers)
    st.coordination_no_rattlers = static_cast<double>(ends_no_rattlers) / (st.particles - st.rattlers);
  st.upper = settings.histogram_max;
  st.histogram.assign(settings.histogram_bins, 0.0);
  if (!st.contacts) return st;
  st.mean_fn = sum_fn / st.contacts;
  st.sliding_fraction = static_cast<double>(st.sliding) / st.contacts;

  std::vector<double> f;
  f.reserve(st.contacts);
  const double width = settings.histogram_max / settings.histogram_bins;
  for (const ContactSample& c : contacts) {
    if (!member[c.i] && !member[c.j]) continue;
    (strong_contact(c.fn, st.mean_fn) ? st.strong : st.weak) += 1;
    const double x = st.mean_fn > 0 ? c.fn / st.mean_fn : 0.0;
    f.push_back(x);
    if (x >= settings.histogram_max) {
      ++st.histogram_overflow;
      continue;
    }
    // A damped contact that is separating can pull (fn < 0): it is counted in the first bin.
    const int bin = x <= 0 ? 0 : std::min(settings.histogram_bins - 1, static_cast<int>(x / width));
    st.histogram[bin] += 1.0;
  }
  for (double& h : st.histogram) h /= st.contacts * width;
  st.tail_rate = exponential_tail_rate(f, settings.tail_from, &st.tail_contacts);
  return st;
}

}  // namespace gouge
