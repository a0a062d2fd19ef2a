// What a file the tools wrote holds, for bin/inspect: its kind (checkpoint, series, contact
// network, contact-statistics or clock-advance table, modulus probe result), clock, particles
// and groups, box, the parameters that differ from the defaults, the provenance chain, the
// series and table columns with their units and ranges, the slip-event table and the probe's
// quantities; as text for people or as JSON for scripts. Reading checks the file as every
// tool does (a damaged file is an Error naming it).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "io/provenance.hpp"

namespace gouge {

struct Column {
  std::string name, unit;
  std::vector<double> values;
};

struct FileReport {
  // kind: "checkpoint", "restart checkpoint", "series", "network", "contact statistics",
  // "clock-advance table", "modulus probe"
  std::string path, kind;
  bool has_clock = false;
  std::int64_t step = 0;
  double time = 0.0;
  double dt = 0.0;  // /gouge/state@dt, 0 when the writer did not record it
  // checkpoints
  std::size_t particles = 0, contacts = 0, bonds = 0, walls = 0;
  std::vector<std::pair<std::string, std::size_t>> groups;  // name, members
  double edges[3] = {0, 0, 0};
  std::vector<std::string> boundary;
  std::map<std::string, std::pair<std::string, std::string>> changed;  // key -> (value, default)
  std::vector<std::string> unknown;                                  // stored keys without a default
  // series: one column per observable (rows share the time of the first); slip events
  std::vector<double> series_time;
  std::vector<Column> series, events;
  // network
  std::size_t network_contacts = 0;
  std::string network_groups;
  double mean_fn = 0.0, strong_fraction = 0.0;
  // tables (analyze-contacts --out, clock-advance --out as .h5): the numeric columns under
  // table_group, each with its unit
  std::string table_group;
  std::vector<Column> table;
  // modulus probe result: every quantity with its unit; the warnings it was written with
  struct Quantity {
    std::string name, unit;
    double value;
  };
  std::vector<Quantity> quantities;
  std::string warnings;
  bool has_provenance = false;
  Provenance provenance;
};

// `defaults`: the persistent keys at their built-in values (a schema of every tool's keys).
FileReport inspect_file(const std::string& path, const std::map<std::string, std::string>& defaults);
std::string report_text(const FileReport& r);
std::string report_json(const FileReport& r);

}  // namespace gouge
