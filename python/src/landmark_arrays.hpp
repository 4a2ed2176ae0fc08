// dqmotion Python bindings: landmark frames <-> a dict of NumPy arrays (see capture.cpp's header).
#pragma once

#include <span>
#include <vector>

#include "common.hpp"
#include "dqm/capture/landmarks.hpp"

namespace dqm::py_bind {
/// The frames of a landmarks dict; std::invalid_argument for a wrong shape, a partly NaN part,
/// a missing size or decreasing times.
std::vector<capture::LandmarkFrame> framesOf(const py::dict& d);
/// The dict of arrays of frames (absent parts all NaN).
py::dict framesDict(std::span<const capture::LandmarkFrame> frames);
}  // namespace dqm::py_bind
