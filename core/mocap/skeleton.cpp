#include "core/mocap/skeleton.h"

#include <unordered_set>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

std::string_view channel_name(Channel c) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition",
                                               "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

int Skeleton::joint_count() const {
  int n = 0;
  for (const Joint& j : joints) n += j.end_site ? 0 : 1;
  return n;
}

int Skeleton::find(std::string_view n) const {
  for (int i = 0; i < size(); ++i)
    if (joints[ix(i)].name == n) return i;
  return -1;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (int i = 0; i < size(); ++i)
    if (joints[ix(i)].parent == joint) out.push_back(i);
  return out;
}

void Skeleton::validate() const {
  std::unordered_set<std::string> names;
  for (int i = 0; i < size(); ++i) {
    const Joint& j = joints[ix(i)];
    if (j.parent >= i) throw InvalidArgument("joint '" + j.name + "' comes before its parent");
    if (!j.end_site && !names.insert(j.name).second) throw InvalidArgument("joint name '" + j.name + "' is used twice");
  }
}

}  // namespace mg
