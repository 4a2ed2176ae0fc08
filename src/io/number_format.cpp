// dqmotion io: shortest round-trip number formatting.
#include "dqm/io/number_format.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace dqm::io {

std::string formatDouble(double v) {
  // no writer puts "nan" or "inf" in a file that its reader would refuse (issue 19)
  if (!std::isfinite(v)) throw std::invalid_argument("cannot write a non-finite number");
  if (v == 0.0) return "0";  // also turns -0 into 0, as JavaScript's Number.toString does
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  if (res.ec != std::errc()) throw std::runtime_error("formatDouble: cannot format number");
  return std::string(buf, res.ptr);
}

}  // namespace dqm::io
