#pragma once
// UTD-MHAD subject 1 under the reference protocol (train trials 1-2, test 3-4, the eight actions,
// the arm circle and the jog unknown), built once per test process, and the match search with
// KEY=VALUE settings: shared by the evaluation and search tests.
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/runtime/search_settings.h"
#include "tests/unit/support.h"

namespace mg::test {

// The match search with KEY=VALUE settings.
inline SearchSettings match_with(const std::vector<std::string>& key_values) {
  return parse_search_settings(SearchMode::match, key_values);
}

inline const std::vector<std::string> kActions{"arm_curl",       "tennis_swing", "tennis_serve", "basketball_shoot",
                                               "baseball_swing", "bowling",      "boxing",       "throw"};
inline const std::vector<std::string> kUnknown{"draw_circle_cw", "jog"};

inline const Protocol& subject1() {
  static const Protocol p = [] {
    EvalOptions o;
    o.actions = kActions;
    o.unknown = kUnknown;
    return prepare_protocol(data_file("utd-mhad/manifest.csv"), parse_row_filter("subject=1;trial=1,2"),
                            parse_row_filter("subject=1;trial=3,4"), o);
  }();
  return p;
}

}  // namespace mg::test
