#pragma once
// The built-in demo performer as a database, built in memory once per test process: 9 actions
// x 5 repetitions and three held default poses, labels per repetition, and the two forearm
// sensors synchronised with the clock offset the demo injected.
#include <map>

#include "core/database/database.h"
#include "core/demo/demo.h"

namespace mg::test {

inline const Database& demo_database(double rate = 60) {
  static std::map<double, Database> cache;
  auto it = cache.find(rate);
  if (it != cache.end()) return it->second;
  std::vector<Take> takes;
  std::vector<TakeEntry> entries;
  for (auto& t : demo::generate()) {
    TakeEntry e;
    e.name = t.take.name;
    e.labels = t.take.labels;
    for (const auto& stream : t.take.sensors) {
      SensorEntry se;
      se.name = stream.name;
      se.site = stream.site;
      se.sync = {SensorSync::Source::manual, t.sensor_offset_s, 1.0, 1.0};
      e.sensors.push_back(se);
    }
    entries.push_back(e);
    takes.push_back(std::move(t.take));
  }
  DatabaseParams p;
  p.rate_hz = rate;
  return cache.emplace(rate, build_database(takes, entries, p)).first->second;
}

}  // namespace mg::test
