// dqmotion io: the track model (track.hpp).
#include "dqm/io/track.hpp"

#include <algorithm>
#include <cctype>

#include "dqm/capture/key_positions.hpp"

namespace dqm::io {

std::size_t PoseTrack::present() const {
  return static_cast<std::size_t>(std::count_if(poses.begin(), poses.end(),
                                                [](const auto& p) { return p.has_value(); }));
}

std::vector<DualQuaternion> PoseTrack::presentPoses() const {
  std::vector<DualQuaternion> out;
  for (const auto& p : poses)
    if (p) out.push_back(*p);
  return out;
}

std::string PoseTrack::partSlug() const { return part ? capture::slug(*part) : std::string(); }

bool PoseTrack::setPart(std::string_view slugOrName) {
  part = partFromText(slugOrName);
  if (part) kind = part->kind;
  return part.has_value();
}

TrackSet TrackSet::emptyLike() const {
  TrackSet s;
  s.width = width;
  s.height = height;
  s.source = source;
  s.frame = frame;
  s.camera = camera;
  return s;
}

double TrackSet::distanceRadius() const {
  return frame == capture::PoseFrame::kCamera ? capture::KeyPositionOptions::metricDefaults().radius
                                              : capture::KeyPositionOptions{}.radius;
}

std::optional<capture::BodyPart> partFromText(std::string_view text) {
  std::string c;
  for (char ch : text) {
    const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    c += (l == ' ' || l == '_') ? '-' : l;
  }
  if (c == "right-hand" || c == "right") return capture::BodyPart::of(capture::Hand::kRight);
  if (c == "left-hand" || c == "left") return capture::BodyPart::of(capture::Hand::kLeft);
  return capture::parseBodyPart(text);
}

namespace {

/// The track of the other role (key positions or continuous) of `of`'s part: same part (or both
/// unknown), not a designed motion; among several, the one named as its files name it.
const PoseTrack* linked(const TrackSet& set, const PoseTrack& of, bool wantKeys) {
  const PoseTrack* first = nullptr;
  for (const auto& t : set.tracks) {
    if (&t == &of || t.motion || t.key_positions != wantKeys || t.part != of.part) continue;
    const bool named = wantKeys ? t.name == of.name + " key positions" : of.name == t.name + " key positions";
    if (named) return &t;
    if (of.part && !first) first = &t;  // an unknown part is linked by name only
  }
  return first;
}

}  // namespace

const PoseTrack* keyPositionsOf(const TrackSet& set, const PoseTrack& continuous) {
  return linked(set, continuous, true);
}

const PoseTrack* continuousOf(const TrackSet& set, const PoseTrack& keys) { return linked(set, keys, false); }

}  // namespace dqm::io
