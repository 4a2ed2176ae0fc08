// Editing a capture with undo (math §5.4 / docs/seed_app.md: Select, Delete, Select Positions,
// Reset Key Positions, Reset Continuous Motion - the seed's reset was a no-op after deletions).
#include "dqm/capture/editing.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dqm::capture {

namespace {
bool earlier(const PoseSample& a, const PoseSample& b) {
  return a.t < b.t || (a.t == b.t && a.frame < b.frame);
}
void alignKeys(std::vector<PoseSample>& keys) {
  for (std::size_t i = 1; i < keys.size(); ++i)
    keys[i].pose = alignedTo(keys[i - 1].pose, keys[i].pose);  // design §3
}
}  // namespace

std::optional<std::size_t> findFrame(const Track& t, std::int64_t frame) {
  // Poses are in time order and frame numbers increase with time.
  const auto it = std::lower_bound(t.poses.begin(), t.poses.end(), frame,
                                   [](const PoseSample& s, std::int64_t f) { return s.frame < f; });
  if (it == t.poses.end() || it->frame != frame) return std::nullopt;
  return static_cast<std::size_t>(it - t.poses.begin());
}

Track& CaptureEditor::track(std::size_t i) {
  if (i >= c_->tracks.size())
    throw std::out_of_range("capture edit: track " + std::to_string(i) + " of " +
                            std::to_string(c_->tracks.size()));
  return c_->tracks[i];
}

void CaptureEditor::record(Op op) {
  if (group_depth_ > 0 && group_open_) {
    steps_.back().push_back(std::move(op));
    return;
  }
  steps_.push_back({std::move(op)});
  if (group_depth_ > 0) group_open_ = true;
}

void CaptureEditor::beginGroup() {
  if (group_depth_++ == 0) group_open_ = false;
}

void CaptureEditor::endGroup() {
  if (group_depth_ > 0 && --group_depth_ == 0) group_open_ = false;
}

bool CaptureEditor::selectKeyPosition(std::size_t ti, std::size_t pose) {
  Track& t = track(ti);
  if (pose >= t.poses.size())
    throw std::out_of_range("capture edit: pose " + std::to_string(pose) + " of " +
                            std::to_string(t.poses.size()));
  const PoseSample& s = t.poses[pose];
  for (const auto& k : t.key_positions)
    if (k.frame == s.frame) return false;  // no duplicate key positions (design §4.9)
  record(KeysWere{ti, t.key_positions});
  const auto at = std::upper_bound(t.key_positions.begin(), t.key_positions.end(), s, earlier);
  t.key_positions.insert(at, s);
  alignKeys(t.key_positions);
  return true;
}

void CaptureEditor::deleteKeyPosition(std::size_t ti, std::size_t key) {
  Track& t = track(ti);
  if (key >= t.key_positions.size())
    throw std::out_of_range("capture edit: key position " + std::to_string(key) + " of " +
                            std::to_string(t.key_positions.size()));
  record(KeysWere{ti, t.key_positions});
  t.key_positions.erase(t.key_positions.begin() + static_cast<std::ptrdiff_t>(key));
}

void CaptureEditor::deletePose(std::size_t ti, std::size_t pose) {
  Track& t = track(ti);
  if (pose >= t.poses.size())
    throw std::out_of_range("capture edit: pose " + std::to_string(pose) + " of " +
                            std::to_string(t.poses.size()));
  record(PoseWasDeleted{ti, pose, t.poses[pose]});
  t.poses.erase(t.poses.begin() + static_cast<std::ptrdiff_t>(pose));
}

void CaptureEditor::selectEveryKth(std::size_t ti, std::size_t k) {
  if (k == 0) throw std::invalid_argument("capture edit: select every k-th pose needs k >= 1");
  Track& t = track(ti);
  record(KeysWere{ti, t.key_positions});
  t.key_positions.clear();
  for (std::size_t i = 0; i < t.poses.size(); i += k) t.key_positions.push_back(t.poses[i]);
  alignKeys(t.key_positions);
}

void CaptureEditor::resetKeyPositions(std::size_t ti) {
  Track& t = track(ti);
  record(KeysWere{ti, t.key_positions});
  t.key_positions.clear();
}

void CaptureEditor::resetPoses(std::size_t ti) {
  Track& t = track(ti);
  record(PosesWere{ti, t.poses});
  t.poses = t.recorded;
}

std::size_t CaptureEditor::selectKeyPositionAtFrame(std::int64_t frame) {
  std::size_t changed = 0;
  beginGroup();
  for (std::size_t i = 0; i < c_->tracks.size(); ++i)
    if (auto p = findFrame(c_->tracks[i], frame))
      if (selectKeyPosition(i, *p)) ++changed;
  endGroup();
  return changed;
}

std::size_t CaptureEditor::deleteFrame(std::int64_t frame) {
  std::size_t changed = 0;
  beginGroup();
  for (std::size_t i = 0; i < c_->tracks.size(); ++i)
    if (auto p = findFrame(c_->tracks[i], frame)) {
      deletePose(i, *p);
      ++changed;
    }
  endGroup();
  return changed;
}

void CaptureEditor::selectEveryKth(std::size_t k) {
  if (k == 0) throw std::invalid_argument("capture edit: select every k-th pose needs k >= 1");
  beginGroup();
  for (std::size_t i = 0; i < c_->tracks.size(); ++i) selectEveryKth(i, k);
  endGroup();
}

void CaptureEditor::resetKeyPositions() {
  beginGroup();
  for (std::size_t i = 0; i < c_->tracks.size(); ++i) resetKeyPositions(i);
  endGroup();
}

void CaptureEditor::resetPoses() {
  beginGroup();
  for (std::size_t i = 0; i < c_->tracks.size(); ++i) resetPoses(i);
  endGroup();
}

bool CaptureEditor::undo() {
  if (steps_.empty()) return false;
  std::vector<Op> ops = std::move(steps_.back());
  steps_.pop_back();
  // Undo the operations of the step in reverse order.
  for (auto it = ops.rbegin(); it != ops.rend(); ++it) {
    std::visit(
        [this](auto& op) {
          using T = std::decay_t<decltype(op)>;
          Track& t = c_->tracks.at(op.track);
          if constexpr (std::is_same_v<T, KeysWere>) {
            t.key_positions = std::move(op.keys);
          } else if constexpr (std::is_same_v<T, PoseWasDeleted>) {
            t.poses.insert(t.poses.begin() + static_cast<std::ptrdiff_t>(op.index), op.sample);
          } else {
            t.poses = std::move(op.poses);
          }
        },
        *it);
  }
  return true;
}

}  // namespace dqm::capture
