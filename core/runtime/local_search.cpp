#include "core/runtime/local_search.h"

#include "core/base/error.h"
#include "core/runtime/match_search.h"
#include "core/runtime/online_search.h"

namespace mg {

const std::vector<std::string>& search_modes() {
  static const std::vector<std::string> modes{"paper", "match"};
  return modes;
}

std::unique_ptr<LocalSearch> make_search(std::string_view mode, const MotionGraph& graph, const Database& db) {
  if (mode == "paper") return std::make_unique<OnlineSearch>(graph, db);
  if (mode == "match") return std::make_unique<MatchSearch>(graph, db);
  throw InvalidArgument("unknown search mode '" + std::string(mode) + "' (paper or match)");
}

}  // namespace mg
