#pragma once
// A database of real recordings from ../shared/data for the tests that need one.
#include <string>
#include <utility>
#include <vector>

#include "core/database/database.h"
#include "tests/unit/support.h"

namespace mg::test {

/// The database of the takes (name, file under ../shared/data), built with `params`.
inline Database database_of(const std::vector<std::pair<std::string, std::string>>& takes, DatabaseParams params = {}) {
  Project p;
  p.database = params;
  for (const auto& [name, file] : takes) {
    TakeEntry e;
    e.name = name;
    e.motion = data_file(file);
    p.takes.push_back(e);
  }
  return build_database(p);
}

}  // namespace mg::test
