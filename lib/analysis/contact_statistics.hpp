// Statistics of the contacts of the gouge at one instant (one frame): coordination number with
// and without rattlers, weak and strong contacts, mean normal force, sliding fraction, and the
// distribution of fn / <fn> with its exponential tail. Computed from a list of contacts
// (gouge_contacts.hpp), so that a hand-built list tests it.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/gouge_contacts.hpp"

namespace gouge {

// Weak contacts carry a normal force below the mean normal contact force of the gouge, strong
// ones at or above it (Ferdowsi et al.; Radjai et al., PRL 80 (1998) 61).
inline bool strong_contact(double fn, double mean_fn) { return fn >= mean_fn; }

struct ContactStatisticsSettings {
  double histogram_max = 5.0;  // bins of fn / <fn> cover [0, histogram_max)
  int histogram_bins = 20;
  double tail_from = 1.0;      // the exponential tail is fitted to fn / <fn> >= tail_from
  // A selected sphere with fewer than this many contacts with non-rattlers is a rattler
  // (removed repeatedly, since removing one can leave a neighbour with too few).
  int rattler_below = 2;
};

struct ContactStatistics {
  long particles = 0;             // selected spheres
  long contacts = 0;              // contacts with at least one selected sphere
  long ends = 0;                  // selected ends of those contacts (a gouge-gouge contact has 2)
  double coordination = 0;        // ends / particles
  long rattlers = 0;
  double coordination_no_rattlers = 0;  // ends between non-rattlers / (particles - rattlers)
  long weak = 0, strong = 0;      // weak + strong = contacts
  double mean_fn = 0;             // mean normal force over the contacts
  long sliding = 0;
  double sliding_fraction = 0;    // sliding / contacts
  std::vector<double> histogram;  // probability density of f = fn / <fn> per bin (integrates to <= 1)
  long histogram_overflow = 0;    // contacts with f >= histogram_max
  double tail_rate = 0;           // beta in P(f) ~ exp(-beta f) for f >= tail_from (0: too few)
  long tail_contacts = 0;
  double bin_width() const { return histogram.empty() ? 0 : upper / histogram.size(); }
  double upper = 0;               // histogram_max used
};

// member[i] != 0 marks the selected spheres (the gouge); contacts come from gouge_contacts()
// with ContactDetail::forces (or any list with fn filled in).
ContactStatistics contact_statistics(const std::vector<ContactSample>& contacts,
                                     const std::vector<std::uint8_t>& member,
                                     const ContactStatisticsSettings& settings = {});

// Maximum-likelihood rate of an exponential tail: for samples x >= from, x - from is taken as
// exponentially distributed, so beta = 1 / mean(x - from) (its standard error is beta /
// sqrt(n)). 0 when fewer than 10 samples lie in the tail. Unlike a line through the log of a
// histogram it needs no bins and weighs every sample once.
double exponential_tail_rate(const std::vector<double>& x, double from, long* count = nullptr);

}  // namespace gouge
