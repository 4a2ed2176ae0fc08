// dqmotion CLI: motion design jobs shared by `design` and `demo`.
//
// Poses are dual quaternions (Q1..Q4, Q0_1..Q0_4; scalar last), read and written as pose CSV
// (io/pose_csv.hpp). A designed motion's CSV has the first column u = k/(N-1), k = 0..N-1.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dqm/io/pose_csv.hpp"
#include "dqm/motion/motion.hpp"

namespace dqm::cli {

struct DesignJob {
  std::filesystem::path input;   ///< key positions: pose CSV or paper table; read once (- = stdin)
  io::FileFormat format = io::FileFormat::kUnknown;  ///< --format: Unknown = from the content
  std::filesystem::path output;  ///< motion samples (pose CSV)
  std::optional<std::filesystem::path> control_points;  ///< also write the control points here
  motion::MotionSpec spec;
  std::size_t samples = 100;  ///< N >= 1 samples at u = k/(N-1), both ends included
  io::PoseColumns columns = io::PoseColumns::kDualQuat;
  bool homogeneous = false;  ///< dq: write Q^(u) as evaluated instead of the unit dual quaternion
  /// fit of a timed input: a step between poses longer than this (s) splits the fit (0: default,
  /// motion::defaultMaxGap).
  double max_gap = 0.0;
};

struct DesignResult {
  std::vector<std::filesystem::path> written;
  std::vector<std::string> notes;  ///< degree clamps, knot fallbacks, skipped gaps
  motion::DesignInfo info;
};

/// Read the keys, design the motion, write the samples (and control points). Throws
/// io::ParseError for bad files, std::invalid_argument / DegeneratePose for bad inputs.
DesignResult runDesignJob(const DesignJob& job);

}  // namespace dqm::cli
