#include "analysis/slip_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "config/units.hpp"

namespace gouge {

void SlipSettings::register_keys(ConfigSchema& s) {
  s.add("slip.noise", &noise, "hysteresis band of the slip detector (mu units)", Range::positive());
  s.add("slip.large_drop", &large_drop, "smallest mu drop counted as a large slip", Range::positive());
  s.add("slip.merge_time", &merge_time,
        "a fall that begins within this time after the previous one ended continues it", Range::non_negative());
}

std::optional<SlipEvent> SlipDetector::emit() {
  SlipEvent e = *pending_;
  pending_.reset();
  e.drop = e.mu_start - e.mu_end;
  e.large = e.drop >= s_.large_drop;
  // Undefined without a previous large onset, and for microslips: NaN, never a 0 that a mean
  // over the column would take for an interval.
  e.recurrence = std::numeric_limits<double>::quiet_NaN();
  if (e.large) {
    if (last_large_onset_ >= 0.0) e.recurrence = e.t_start - last_large_onset_;
    last_large_onset_ = e.t_start;
  }
  events_.push_back(e);
  return e;
}

std::optional<SlipEvent> SlipDetector::feed(double t, double mu, double ke) {
  if (!std::isfinite(mu)) return lose_track();
  if (!started_) {
    started_ = true;
    t_ext_ = t;
    mu_ext_ = mu;
    ke_max_ = ke;
    return std::nullopt;
  }
  // A pending event is final once no new fall began within merge_time of its end.
  std::optional<SlipEvent> out;
  if (pending_ && t > pending_->t_end + s_.merge_time && !(falling_ && t_peak_ <= pending_->t_end + s_.merge_time))
    out = emit();

  if (!falling_) {
    if (mu >= mu_ext_) {
      t_ext_ = t;
      mu_ext_ = mu;
    } else if (mu < mu_ext_ - s_.noise) {  // the maximum was a peak: a fall begins there
      falling_ = true;
      t_peak_ = t_ext_;
      mu_peak_ = mu_ext_;
      t_ext_ = t;
      mu_ext_ = mu;
      ke_max_ = ke;
    }
    return out;
  }
  ke_max_ = std::max(ke_max_, ke);
  if (mu <= mu_ext_) {
    t_ext_ = t;
    mu_ext_ = mu;
    return out;
  }
  if (mu <= mu_ext_ + s_.noise) return out;
  // The minimum was a trough: this fall is complete; it continues a pending event if it began
  // within merge_time of that event's end.
  if (pending_ && t_peak_ <= pending_->t_end + s_.merge_time) {
    pending_->t_end = t_ext_;
    pending_->mu_end = std::min(pending_->mu_end, mu_ext_);
    pending_->ke_peak = std::max(pending_->ke_peak, ke_max_);
  } else {
    if (pending_) out = emit();
    pending_ = SlipEvent{t_peak_, t_ext_, mu_peak_, mu_ext_, 0.0, ke_max_, false, 0.0};
  }
  falling_ = false;
  t_ext_ = t;
  mu_ext_ = mu;
  return out;
}

std::optional<SlipEvent> SlipDetector::lose_track() {
  // An event whose trough was confirmed before the gap is complete; a fall still in progress has
  // no trough, and the next peak is searched afresh once mu is defined again.
  std::optional<SlipEvent> out;
  if (pending_) out = emit();
  started_ = falling_ = false;
  return out;
}

std::optional<SlipEvent> SlipDetector::flush() {
  if (!pending_) return std::nullopt;
  return emit();
}

std::vector<SlipEvent> detect_slips(const std::vector<double>& t, const std::vector<double>& mu,
                                    const std::vector<double>& ke, const SlipSettings& s) {
  SlipDetector d(s);
  for (std::size_t k = 0; k < t.size(); ++k) d.feed(t[k], mu[k], ke.empty() ? 0.0 : ke[k]);
  d.flush();
  return d.events();
}

namespace {

// Mean, population standard deviation and their ratio; NaN where undefined.
void moments(const std::vector<double>& v, double& mean, double& sd, double& cv) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mean = sd = cv = nan;
  if (v.empty()) return;
  double sum = 0;
  for (double x : v) sum += x;
  mean = sum / v.size();
  if (v.size() < 2) return;
  double sq = 0;
  for (double x : v) sq += (x - mean) * (x - mean);
  sd = std::sqrt(sq / v.size());
  cv = sd / mean;
}

}  // namespace

SlipStatistics summarize_slips(const std::vector<SlipEvent>& events) {
  SlipStatistics st;
  std::vector<double> drops, intervals;
  double last_onset = 0;
  for (const auto& e : events) {
    if (!e.large) {
      ++st.micro;
      continue;
    }
    if (st.large > 0) intervals.push_back(e.t_start - last_onset);
    last_onset = e.t_start;
    ++st.large;
    drops.push_back(e.drop);
  }
  moments(drops, st.drop_mean, st.drop_sd, st.drop_cv);
  moments(intervals, st.recurrence_mean, st.recurrence_sd, st.recurrence_cv);
  return st;
}

void print_slip_report(std::FILE* out, const std::vector<SlipEvent>& events) {
  // The unit of every column under its name (mu is dimensionless).
  std::fprintf(out, "%-9s %-10s %-10s %-8s %-8s %-8s %-13s %s\n", "event", "t_start", "t_end", "mu0", "mu1", "drop",
               "ke_peak", "recurrence");
  std::fprintf(out, "%-9s %-10s %-10s %-8s %-8s %-8s %-13s %s\n", "", "[t0]", "[t0]", "[-]", "[-]", "[-]",
               "[M0 L0^2/t0^2]", "[t0]");
  int index = 0;
  for (const auto& e : events)
    if (e.large) {
      char recurrence[32] = "-";  // the first large slip has none
      if (std::isfinite(e.recurrence)) std::snprintf(recurrence, sizeof recurrence, "%.4f", e.recurrence);
      std::fprintf(out, "%-9d %-10.4f %-10.4f %-8.4f %-8.4f %-8.4f %-13.4g %s\n", ++index, e.t_start, e.t_end,
                   e.mu_start, e.mu_end, e.drop, e.ke_peak, recurrence);
    }
  std::fprintf(out, "large slips: %d, microslips: %zu\n", index, events.size() - index);
  const SlipStatistics st = summarize_slips(events);
  if (st.large >= 3)
    std::fprintf(out, "large-slip drop %.4f +- %.4f (cv %.2f), recurrence %.3f +- %.3f t0 (cv %.2f)\n", st.drop_mean,
                 st.drop_sd, st.drop_cv, st.recurrence_mean, st.recurrence_sd, st.recurrence_cv);
  else if (st.large == 2)
    std::fprintf(out, "large-slip drop %.4f +- %.4f, recurrence %.3f t0 (one interval)\n", st.drop_mean, st.drop_sd,
                 st.recurrence_mean);
}

}  // namespace gouge

namespace gouge {

void write_slip_events(const h5::File& f, const std::vector<SlipEvent>& events) {
  const hsize_t n = events.size();
  std::vector<double> cols[7];
  std::vector<std::int8_t> large;
  for (const auto& e : events) {
    const double v[7] = {e.t_start, e.t_end, e.mu_start, e.mu_end, e.drop, e.ke_peak, e.recurrence};
    for (int c = 0; c < 7; ++c) cols[c].push_back(v[c]);
    large.push_back(e.large ? 1 : 0);
  }
  using namespace units::symbol;
  static const char* names[7] = {"t_start", "t_end", "mu_start", "mu_end", "drop", "ke_peak", "recurrence"};
  static const char* unit[7] = {kTime, kTime, "1", "1", "1", kEnergy, kTime};
  for (int c = 0; c < 7; ++c) {
    const std::string path = std::string("/gouge/slip_events/") + names[c];
    h5::write(f, path, cols[c], {{n}});
    h5::set_unit(f, path, unit[c]);
  }
  h5::write(f, "/gouge/slip_events/large", large, {{n}});
  h5::set_unit(f, "/gouge/slip_events/large", "1");  // a flag: 1 large slip, 0 microslip
}

std::vector<SlipEvent> read_slip_events(const h5::File& f) {
  const std::string g = "/gouge/slip_events/";
  auto t0 = h5::read_doubles(f, g + "t_start", {0});
  const hsize_t n = t0.size();
  auto t1 = h5::read_doubles(f, g + "t_end", {n}), m0 = h5::read_doubles(f, g + "mu_start", {n}),
       m1 = h5::read_doubles(f, g + "mu_end", {n}), drop = h5::read_doubles(f, g + "drop", {n}),
       ke = h5::read_doubles(f, g + "ke_peak", {n}), rec = h5::read_doubles(f, g + "recurrence", {n});
  auto large = h5::read_ints(f, g + "large", {n});
  std::vector<SlipEvent> out;
  for (hsize_t k = 0; k < n; ++k) out.push_back({t0[k], t1[k], m0[k], m1[k], drop[k], ke[k], large[k] != 0, rec[k]});
  return out;
}

}  // namespace gouge
