// dqmotion io: number formatting shared by the writers.
//
// Writers print doubles in the SHORTEST form that reads back to the same double (std::to_chars),
// so that write -> read round trips are exact.
#pragma once

#include <string>

namespace dqm::io {

/// Shortest round-trip decimal form of a finite double ("-0" is printed as "0"); a NaN or an
/// infinity throws std::invalid_argument (never written to a file).
std::string formatDouble(double v);

}  // namespace dqm::io
