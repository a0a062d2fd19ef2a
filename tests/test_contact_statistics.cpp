// Per-frame contact statistics on hand-built contact sets whose answers are counted by hand:
// weak/strong split at the mean (equality is strong), coordination with and without
// rattlers (including a rattler whose removal makes its neighbour one), contacts with the
// blocks, sliding fraction, the normalised histogram, and the exponential-tail estimate on
// samples of a known rate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/contact_statistics.hpp"
#include "core/error.hpp"

using namespace gouge;

namespace {

ContactSample contact(Index i, Index j, double fn, bool sliding = false) {
  ContactSample c;
  c.i = i;
  c.j = j;
  c.branch = Vec3(1, 0, 0);
  c.overlap = 0.01;
  c.sliding = sliding;
  c.fn = fn;
  return c;
}

}  // namespace

// Spheres 0..5 are gouge, 6 is a block sphere. Contacts:
//   0-1 (fn 1), 1-2 (fn 2), 2-0 (fn 3): a triangle, each with 2 contacts
//   2-6 (fn 6, sliding): gouge to block
//   3-4 (fn 4), 3-2 (fn 4): 4 has only one contact, 3 has two
//   5: no contacts
TEST(ContactStatistics, HandBuiltSet) {
  const std::vector<std::uint8_t> gouge = {1, 1, 1, 1, 1, 1, 0};
  std::vector<ContactSample> cs = {contact(0, 1, 1.0), contact(1, 2, 2.0), contact(0, 2, 3.0),
                                   contact(2, 6, 6.0, true), contact(3, 4, 4.0), contact(3, 2, 4.0)};
  // Degrees: 0:2, 1:2, 2:4 (0,1,6,3), 3:2 (4,2), 4:1, 5:0, 6:1 (block).
  // Rattlers: 4 (1 contact) and 5 (none); removing 4 leaves 3 with one contact (to 2): rattler.
  // Removing 3 leaves 2 with 3 (0, 1, 6): not a rattler. So rattlers = {3, 4, 5}.
  const ContactStatistics st = contact_statistics(cs, gouge);
  EXPECT_EQ(st.particles, 6);
  EXPECT_EQ(st.contacts, 6);
  EXPECT_EQ(st.ends, 11);  // 5 gouge-gouge contacts (2 ends) and one with the block (1 end)
  EXPECT_DOUBLE_EQ(st.coordination, 11.0 / 6.0);
  EXPECT_EQ(st.rattlers, 3) << "the repeated removal makes 3 a rattler after 4";
  // Among non-rattlers {0, 1, 2}: 0-1, 1-2, 0-2 (2 ends each) and 2-6 (1 end) = 7 ends.
  EXPECT_DOUBLE_EQ(st.coordination_no_rattlers, 7.0 / 3.0);
  // Mean fn = (1 + 2 + 3 + 6 + 4 + 4) / 6 = 20 / 6 = 3.333: weak are 1, 2, 3; strong 6, 4, 4.
  EXPECT_DOUBLE_EQ(st.mean_fn, 20.0 / 6.0);
  EXPECT_EQ(st.weak, 3);
  EXPECT_EQ(st.strong, 3);
  EXPECT_EQ(st.sliding, 1);
  EXPECT_DOUBLE_EQ(st.sliding_fraction, 1.0 / 6.0);
  // Histogram of f = fn / <fn>: 0.3, 0.6, 0.9, 1.8, 1.2, 1.2 in bins of 0.25 up to 5.
  ASSERT_EQ(st.histogram.size(), 20u);
  const double w = 0.25, norm = 1.0 / (6 * w);
  EXPECT_DOUBLE_EQ(st.histogram[1], norm);      // 0.3
  EXPECT_DOUBLE_EQ(st.histogram[2], norm);      // 0.6
  EXPECT_DOUBLE_EQ(st.histogram[3], norm);      // 0.9
  EXPECT_DOUBLE_EQ(st.histogram[4], 2 * norm);  // 1.2, 1.2
  EXPECT_DOUBLE_EQ(st.histogram[7], norm);      // 1.8
  double integral = 0;
  for (double h : st.histogram) integral += h * w;
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_EQ(st.histogram_overflow, 0);
  EXPECT_EQ(st.tail_rate, 0.0) << "3 tail samples are too few for a fit";
  EXPECT_EQ(st.tail_contacts, 3);
}

TEST(ContactStatistics, EqualForcesAreStrongAndBlockContactsAreOutside) {
  const std::vector<std::uint8_t> gouge = {1, 1, 0, 0};
  const std::vector<ContactSample> cs = {contact(0, 1, 2.0), contact(1, 2, 2.0), contact(2, 3, 50.0)};
  const ContactStatistics st = contact_statistics(cs, gouge);
  EXPECT_EQ(st.contacts, 2) << "the block-block contact is not a gouge contact";
  EXPECT_EQ(st.strong, 2) << "fn equal to the mean is strong (at or above)";
  EXPECT_EQ(st.weak, 0);
  EXPECT_DOUBLE_EQ(st.mean_fn, 2.0);
  // Sphere 0 has one contact; without it, sphere 1 keeps only its block contact: a rattler too.
  EXPECT_EQ(st.rattlers, 2);
  EXPECT_EQ(st.coordination_no_rattlers, 0.0);
  const ContactStatistics none = contact_statistics({}, gouge);
  EXPECT_EQ(none.contacts, 0);
  EXPECT_EQ(none.rattlers, 2);
  EXPECT_EQ(none.coordination, 0.0);
}

TEST(ContactStatistics, RefusesContactsOutsideTheState) {
  EXPECT_THROW(contact_statistics({contact(0, 5, 1.0)}, {1, 1}), Error);
}

TEST(ExponentialTail, RecoversAKnownRate) {
  std::mt19937_64 rng(11);
  const double beta = 1.6;
  std::exponential_distribution<double> tail(beta);
  std::uniform_real_distribution<double> body(0.0, 1.0);
  std::vector<double> f;
  for (int k = 0; k < 4000; ++k) f.push_back(body(rng));        // below the tail: ignored
  for (int k = 0; k < 2000; ++k) f.push_back(1.0 + tail(rng));  // P(f) ~ exp(-beta f), f >= 1
  long n = 0;
  const double est = exponential_tail_rate(f, 1.0, &n);
  EXPECT_EQ(n, 2000);
  EXPECT_NEAR(est, beta, 4.0 * beta / std::sqrt(2000.0));
  EXPECT_GT(std::abs(exponential_tail_rate(f, 0.0) - beta), 0.3) << "the body must not be mistaken for the tail";
}
