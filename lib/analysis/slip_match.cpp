#include "analysis/slip_match.hpp"

#include "core/error.hpp"

namespace gouge {

std::optional<StickMetadata> read_stick_metadata(const h5::File& f, const std::string& g) {
  if (!h5::exists(f, g)) return std::nullopt;
  StickMetadata m;
  m.time = h5::attr_double(f, g, "time");
  m.stick_start = h5::attr_double(f, g, "stick_start");
  m.slip_onset = h5::attr_double(f, g, "slip_onset");
  m.recurrence = h5::attr_double(f, g, "recurrence");
  m.mu_drop = h5::attr_double(f, g, "mu_drop");
  m.fraction = h5::attr_double(f, g, "fraction");
  m.has_mu_levels = h5::has_attr(f, g, "mu_peak") && h5::has_attr(f, g, "mu_trough");
  if (m.has_mu_levels) {
    m.mu_peak = h5::attr_double(f, g, "mu_peak");
    m.mu_trough = h5::attr_double(f, g, "mu_trough");
  }
  return m;
}

void write_stick_metadata(const h5::File& f, const std::string& g, const StickMetadata& m) {
  h5::create_group(f, g);
  const std::pair<const char*, double> values[] = {
      {"time", m.time},       {"stick_start", m.stick_start}, {"slip_onset", m.slip_onset},
      {"recurrence", m.recurrence}, {"mu_drop", m.mu_drop},   {"fraction", m.fraction}};
  for (const auto& [name, v] : values) h5::set_attr(f, g, name, v);
  if (m.has_mu_levels) {
    h5::set_attr(f, g, "mu_peak", m.mu_peak);
    h5::set_attr(f, g, "mu_trough", m.mu_trough);
  }
}

void SlipMatchSettings::register_keys(ConfigSchema& s) {
  s.add("match.release", &release,
        "the slip of the reference event is the first one from the vibration on that falls by at least "
        "release * drop of the reference event, down to mu_peak - release * drop or below",
        Range{0.0, 1.5, true}, false);
  s.add("match.mu_level", &mu_level, "> 0: match the first slip that takes mu down to this level instead (any drop)",
        Range::non_negative(), false);
}

std::optional<SlipEvent> SlipMatch::first(const std::vector<SlipEvent>& events) const {
  for (const auto& e : events)
    if (matches(e)) return e;
  return std::nullopt;
}

SlipMatch match_for(const std::optional<StickMetadata>& stick, const SlipMatchSettings& s, double after,
                    const std::string& origin) {
  SlipMatch m;
  m.after = after;
  if (s.mu_level > 0) {
    m.mu_level = s.mu_level;
  } else if (stick && stick->has_mu_levels) {
    m.mu_level = stick->mu_peak - s.release * stick->mu_drop;
    m.min_drop = s.release * stick->mu_drop;
  } else {
    throw UsageError(origin + ": no reference event with mu levels in /gouge/stick; give --match.mu_level");
  }
  return m;
}

}  // namespace gouge
