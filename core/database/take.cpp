#include "core/database/take.h"

namespace mg {

int Take::frames() const {
  if (motion) return motion->frames;
  if (markers) return markers->frames;
  return 0;
}

double Take::rate_hz() const {
  if (motion) return motion->rate_hz;
  if (markers) return markers->rate_hz;
  if (!sensors.empty()) return sensors.front().rate_hz;
  return 0.0;
}

double Take::duration_s() const {
  if (motion) return motion->duration_s();
  if (markers) return markers->duration_s();
  if (!sensors.empty()) return sensors.front().duration_s();
  return 0.0;
}

}  // namespace mg
