#include "core/runtime/playback.h"

#include "core/base/error.h"

namespace mg {

Playback play_stream(const MotionGraph& graph, const Database& db, const LiveFrames& input,
                     const SearchSettings& settings, bool synthesize, const std::function<bool(int, int)>& progress) {
  if (input.sites != db.sensor_count())
    throw InvalidArgument("the stream has " + std::to_string(input.sites) + " sensor sites, the database " +
                          std::to_string(db.sensor_count()));
  auto search = make_search(graph, db, settings);
  std::optional<Synthesizer> synth;
  Playback out;
  if (synthesize) {
    synth.emplace(db);
    out.motion.emplace();
  }
  out.walk.reserve(static_cast<std::size_t>(input.frames));
  out.input = input;
  for (int t = 0; t < input.frames; ++t) {
    if (progress && t % 256 == 0 && !progress(t, input.frames)) throw Cancelled();
    const SearchStep s = search->step(input.acc_at(t), input.gyro_at(t));
    out.walk.push_back({s.clip, s.node, s.frame, s.d_min, s.threshold, s.transition ? s.chosen : -1, s.why});
    if (synth) {
      synth->push(s.frame);
      append_pose(*out.motion, synth->pose());
    }
  }
  if (synth) out.skeleton = synth->skeleton();
  return out;
}

std::vector<SensorStream> streams_for_sites(const std::vector<SensorStream>& sensors,
                                            const std::vector<std::string>& sites, const std::string& site) {
  std::vector<SensorStream> out;
  for (const auto& want : sites) {
    const SensorStream* pick = nullptr;
    for (const auto& s : sensors)
      if (s.site == want || s.name == want || s.name.rfind(want, 0) == 0) pick = &s;
    if (!pick && sensors.size() == 1 && sites.size() == 1 && (site.empty() || site == want)) pick = &sensors.front();
    if (!pick)
      throw InvalidArgument("no sensor for the site '" + want + "' (" + std::to_string(sensors.size()) + " sensors)");
    out.push_back(*pick);
  }
  return out;
}

}  // namespace mg
