// Agreement of two landmark sequences (dqmotion's tracker vs Google's JS Holistic), as the issue's
// bars define it: detection agreement (pose present in both or in neither), pose error in % of the
// image width over landmarks both call visible (visibility ≥ 0.5), hand error in % of the palm
// size (reference wrist → middle-finger MCP) over hands both found. Shared by
// bench/driver_compare.cpp and the committed-reference test. Also reads the reference harness's
// JSONL (tools/reference/run_reference.mjs: design §7's format plus "latency_ms").
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqm/capture/landmarks.hpp"

namespace dqm::vision::testing {

struct Agreement {
  long frames = 0;
  long pose_agree = 0;  ///< frames where both or neither found a pose
  long pose_both = 0;
  double pose_mean = 0, pose_p95 = 0;  ///< % of image width
  long hand_agree = 0, hand_slots = 0;  ///< per side and frame: both or neither found the hand
  long hand_both = 0;
  double hand_mean = 0, hand_p95 = 0;  ///< % of palm size
  double palm_median = 0;               ///< the reference's palm size (wrist to middle MCP), pixels
  double detectionAgreement() const { return frames ? static_cast<double>(pose_agree) / static_cast<double>(frames) : 0; }
  double handAgreement() const { return hand_slots ? static_cast<double>(hand_agree) / static_cast<double>(hand_slots) : 0; }
};

inline double percentile95(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

inline Agreement compareLandmarks(const std::vector<capture::LandmarkFrame>& ours,
                                  const std::vector<capture::LandmarkFrame>& ref) {
  if (ours.size() != ref.size()) throw std::invalid_argument("compareLandmarks: sequences differ in length");
  Agreement a;
  std::vector<double> pe, he, palms;
  for (std::size_t k = 0; k < ours.size(); ++k) {
    const auto& o = ours[k];
    const auto& r = ref[k];
    const double W = r.width, H = r.height;
    ++a.frames;
    if (o.pose.has_value() == r.pose.has_value()) ++a.pose_agree;
    if (o.pose && r.pose) {
      ++a.pose_both;
      for (std::size_t i = 0; i < o.pose->size(); ++i) {
        const auto& p = (*o.pose)[i];
        const auto& q = (*r.pose)[i];
        if (p.visibility < 0.5 || q.visibility < 0.5) continue;
        pe.push_back(100.0 * std::hypot((p.x - q.x) * W, (p.y - q.y) * H) / W);
      }
    }
    for (auto side : {&capture::LandmarkFrame::left_hand, &capture::LandmarkFrame::right_hand}) {
      const auto& oh = o.*side;
      const auto& rh = r.*side;
      ++a.hand_slots;
      if (oh.has_value() == rh.has_value()) ++a.hand_agree;
      if (!oh || !rh) continue;
      ++a.hand_both;
      const auto& w = (*rh)[capture::hand::kWrist];
      const auto& m = (*rh)[capture::hand::kMiddleMcp];
      const double palm = std::hypot((w.x - m.x) * W, (w.y - m.y) * H);
      if (palm <= 0) continue;
      palms.push_back(palm);
      for (std::size_t i = 0; i < oh->size(); ++i)
        he.push_back(100.0 * std::hypot(((*oh)[i].x - (*rh)[i].x) * W, ((*oh)[i].y - (*rh)[i].y) * H) / palm);
    }
  }
  a.pose_mean = mean(pe);
  a.pose_p95 = percentile95(pe);
  a.hand_mean = mean(he);
  a.hand_p95 = percentile95(he);
  if (!palms.empty()) {
    std::nth_element(palms.begin(), palms.begin() + static_cast<std::ptrdiff_t>(palms.size() / 2), palms.end());
    a.palm_median = palms[palms.size() / 2];
  }
  return a;
}

/// Reads landmark JSONL (design §7 keys; "latency_ms" collected when present).
inline std::vector<capture::LandmarkFrame> readReferenceJsonl(const std::string& path,
                                                              std::vector<double>* latency = nullptr) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<capture::LandmarkFrame> out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error(path + ":" + std::to_string(n) + ": not JSON");
    capture::LandmarkFrame f;
    f.t = j.at("t").get<double>();
    f.frame = j.at("frame").get<std::int64_t>();
    f.width = j.at("width").get<int>();
    f.height = j.at("height").get<int>();
    if (!j.at("pose").is_null()) {
      capture::PoseLandmarks p;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& v = j["pose"].at(i);
        p[i] = {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>(), v.at(3).get<double>()};
      }
      f.pose = p;
    }
    for (const char* key : {"left_hand", "right_hand"}) {
      if (j.at(key).is_null()) continue;
      capture::HandLandmarks h;
      for (std::size_t i = 0; i < h.size(); ++i) {
        const auto& v = j[key].at(i);
        h[i] = {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
      }
      (std::string(key) == "left_hand" ? f.left_hand : f.right_hand) = h;
    }
    if (latency && j.contains("latency_ms")) latency->push_back(j["latency_ms"].get<double>());
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace dqm::vision::testing
