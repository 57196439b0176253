#include "core/mocap/marker_set.h"
#include "core/base/index.h"

namespace mg {

int MarkerSet::find(std::string_view name) const {
  int found = -1;
  for (int i = 0; i < markers(); ++i) {
    const std::string& n = names[ix(i)];
    if (n == name) return i;
    const auto colon = n.rfind(':');
    if (colon != std::string::npos && std::string_view(n).substr(colon + 1) == name) {
      if (found >= 0) return -1;  // ambiguous between subjects
      found = i;
    }
  }
  return found;
}

double MarkerSet::gap_fraction() const {
  if (positions.empty()) return 0.0;
  std::size_t gaps = 0;
  for (const auto& p : positions) gaps += std::isnan(p.x()) ? 1 : 0;
  return static_cast<double>(gaps) / static_cast<double>(positions.size());
}

}  // namespace mg
