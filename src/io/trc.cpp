// dqmotion io: OpenSim .trc reader and writer (design §7). Layout and conventions: trc.hpp.
#include "dqm/io/trc.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {

const char* const kHeaderKeys[] = {"DataRate",   "CameraRate",   "NumFrames",
                                   "NumMarkers", "Units",        "OrigDataRate",
                                   "OrigDataStartFrame", "OrigNumFrames"};

/// Metres per unit of the file.
double unitsPerPx(TrcUnits u, double px_per_m) {
  switch (u) {
    case TrcUnits::kMillimetres: return 1000.0 / px_per_m;
    case TrcUnits::kMetres: return 1.0 / px_per_m;
    case TrcUnits::kPixels: return 1.0;
  }
  return 1.0;
}

/// W -> file axes (trc.hpp): OpenSim X = W z, Y = W y, Z = -W x.
Vec3 toAxes(const Vec3& w, TrcAxes a) {
  if (a == TrcAxes::kW) return w;
  return {w.z(), w.y(), -w.x()};
}
Vec3 fromAxes(const Vec3& f, TrcAxes a) {
  if (a == TrcAxes::kW) return f;
  return {-f.z(), f.y(), f.x()};
}

bool hasTabOrNewline(const std::string& s) {
  return s.find_first_of("\t\r\n") != std::string::npos;
}

/// A missing coordinate: an empty cell or NaN (any case), as OpenSim's TRCFileAdapter reads
/// missing markers (empty cells) and writes them (NaN).
bool isMissingCell(std::string_view cell) {
  const std::string_view t = trim(cell);
  if (t.empty()) return true;
  if (t.size() != 3) return false;
  auto lo = [](char c) { return static_cast<char>(c | 0x20); };
  return lo(t[0]) == 'n' && lo(t[1]) == 'a' && lo(t[2]) == 'n';
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t p = text.find('\n', start);
    if (p == std::string::npos) {
      if (start < text.size()) lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, p - start));
    start = p + 1;
  }
  for (auto& l : lines)
    if (!l.empty() && l.back() == '\r') l.pop_back();
  return lines;
}

}  // namespace

std::string toString(TrcUnits u) {
  switch (u) {
    case TrcUnits::kMillimetres: return "mm";
    case TrcUnits::kMetres: return "m";
    case TrcUnits::kPixels: return "px";
  }
  return "mm";
}

TrcUnits trcUnitsFromString(const std::string& s) {
  if (s == "mm") return TrcUnits::kMillimetres;
  if (s == "m") return TrcUnits::kMetres;
  if (s == "px") return TrcUnits::kPixels;
  throw std::invalid_argument("unknown TRC units '" + s + "' (expected mm, m or px)");
}

std::string toString(TrcAxes a) { return a == TrcAxes::kW ? "W" : "OpenSim"; }

TrcAxes trcAxesFromString(const std::string& s) {
  if (s == "W" || s == "w") return TrcAxes::kW;
  if (s == "OpenSim" || s == "opensim") return TrcAxes::kOpenSim;
  throw std::invalid_argument("unknown TRC axes '" + s + "' (expected W or OpenSim)");
}

bool looksLikeTrc(const std::string& head) {
  return trim(head).substr(0, 12) == "PathFileType";
}

std::string formatTrc(const TrcTrajectories& data, const TrcWriteOptions& opt) {
  if (!(opt.px_per_m > 0) || !std::isfinite(opt.px_per_m))
    throw std::invalid_argument("TRC: px_per_m must be a positive number");
  const std::size_t nf = data.times.size(), nm = data.markers.size();
  if (data.positions.size() != nf)
    throw std::invalid_argument("TRC: " + std::to_string(data.positions.size()) +
                                " frames of positions but " + std::to_string(nf) + " times");
  for (const auto& m : data.markers)
    if (m.empty() || hasTabOrNewline(m))
      throw std::invalid_argument("TRC: marker name '" + m + "' is empty or has a tab/newline");
  if (hasTabOrNewline(opt.file_name) || hasTabOrNewline(opt.source))
    throw std::invalid_argument("TRC: file name / source must not contain tabs or newlines");
  double rate = data.data_rate;
  if (!(rate > 0)) {
    rate = 30.0;  // a stated default when one frame gives no interval
    if (nf >= 2 && data.times.back() > data.times.front())
      rate = static_cast<double>(nf - 1) / (data.times.back() - data.times.front());
  }
  const double pxPerM = opt.metric ? 1.0 : opt.px_per_m;  // metric: positions are metres
  const double k = unitsPerPx(opt.units, pxPerM);
  // The rate to 9 significant digits: a rate estimated from times 0.1 s apart reads 10, not
  // 9.999999999999998 (the times themselves are written exactly).
  const double mag = std::pow(10.0, 8 - std::floor(std::log10(rate)));
  const std::string r = formatDouble(std::round(rate * mag) / mag);

  std::ostringstream o;
  o << "PathFileType\t4\t(X/Y/Z)\t" << (opt.file_name.empty() ? "dqmotion.trc" : opt.file_name)
    << "\tdqmotion: axes=" << toString(opt.axes) << " px_per_m=" << formatDouble(pxPerM)
    << (opt.metric ? " frame=C(metres, origin at the camera, x right, y up, z toward the viewer)"
                   : " frame=W(x right, y up, z toward camera; pixels)")
    // p_file = R p_frame, R row-major (rows /-separated): the axes' rotation (trc.hpp)
    << " rotation_from_frame="
    << (opt.axes == TrcAxes::kOpenSim ? "0,0,1/0,1,0/-1,0,0" : "1,0,0/0,1,0/0,0,1");
  if (!opt.what.empty()) {
    std::string w = opt.what;  // one token: "key positions" -> key_positions
    for (auto& c : w)
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
    o << " what=" << w;
  }
  if (!opt.source.empty()) o << " source=" << opt.source;
  o << "\n";
  for (std::size_t i = 0; i < 8; ++i) o << (i ? "\t" : "") << kHeaderKeys[i];
  o << "\n"
    << r << "\t" << r << "\t" << nf << "\t" << nm << "\t" << toString(opt.units) << "\t" << r
    << "\t1\t" << nf << "\n";
  o << "Frame#\tTime";
  for (const auto& m : data.markers) o << "\t" << m << "\t\t";
  o << "\n\t";
  for (std::size_t j = 0; j < nm; ++j)
    o << "\tX" << j + 1 << "\tY" << j + 1 << "\tZ" << j + 1;
  o << "\n\n";
  for (std::size_t f = 0; f < nf; ++f) {
    if (data.positions[f].size() != nm)
      throw std::invalid_argument("TRC: frame " + std::to_string(f) + " has " +
                                  std::to_string(data.positions[f].size()) + " markers, expected " +
                                  std::to_string(nm));
    if (!std::isfinite(data.times[f]))
      throw std::invalid_argument("TRC: time of frame " + std::to_string(f) + " is not finite");
    o << f + 1 << "\t" << formatDouble(data.times[f]);
    for (const auto& p : data.positions[f]) {
      if (!p) {
        // NaN, never empty cells: OpenSim's tokenizer drops a row's trailing empty cells, so a
        // row ending in a missing marker would be refused (FileAdapter::tokenize; issue 14)
        o << "\tNaN\tNaN\tNaN";
        continue;
      }
      if (!p->allFinite())
        throw std::invalid_argument("TRC: non-finite position in frame " + std::to_string(f));
      const Vec3 v = toAxes(*p, opt.axes) * k;
      o << "\t" << formatDouble(v.x()) << "\t" << formatDouble(v.y()) << "\t"
        << formatDouble(v.z());
    }
    o << "\n";
  }
  return o.str();
}

void writeTrc(const std::filesystem::path& path, const TrcTrajectories& data,
              const TrcWriteOptions& options) {
  TrcWriteOptions opt = options;
  if (opt.file_name.empty()) opt.file_name = path.filename().string();
  writeFileAtomically(path, formatTrc(data, opt));
}

namespace {

/// Line 1: PathFileType 4 (X/Y/Z) name [dqmotion note: axes=, px_per_m=, frame=, what=, source=].
void readPathFileType(const std::string& line, const std::string& file, const TrcReadOptions& ropt, TrcFile& out) {
  const auto f = split(line, '\t');
  if (trim(f[0]) != "PathFileType")
    throw ParseError(file, 1, "PathFileType", "not a TRC file (line 1 must start PathFileType)");
  if (f.size() < 3 || trim(f[1]) != "4")
    throw ParseError(file, 1, "PathFileType", "only PathFileType 4 is supported");
  if (trim(f[2]) != "(X/Y/Z)")
    throw ParseError(file, 1, "PathFileType", "expected (X/Y/Z) after PathFileType 4");
  if (f.size() > 3) out.file_name = std::string(trim(f[3]));
  bool note = false;
  for (std::size_t i = 4; i < f.size(); ++i) {
    std::string_view s = trim(f[i]);
    if (s.substr(0, 9) != "dqmotion:") continue;
    note = true;
    std::string rest(s.substr(9));
    // key=value tokens; source= runs to the end of the note
    const auto src = rest.find(" source=");
    if (src != std::string::npos) {
      out.source = rest.substr(src + 8);
      rest = rest.substr(0, src);
    }
    std::istringstream ts(rest);
    std::string tok;
    bool haveScale = false, haveAxes = false;
    while (ts >> tok) {
      const auto eq = tok.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = tok.substr(0, eq), val = tok.substr(eq + 1);
      if (key == "axes") {
        try {
          out.axes = trcAxesFromString(val);
        } catch (const std::invalid_argument& e) {
          throw ParseError(file, 1, "axes", e.what());
        }
        haveAxes = true;
      } else if (key == "px_per_m") {
        const auto v = parseFinite(val);
        if (!v || !(*v > 0)) throw ParseError(file, 1, "px_per_m", "not a positive number");
        out.px_per_m = *v;
        haveScale = true;
      } else if (key == "frame") {
        out.metric = val.rfind("C", 0) == 0;
      } else if (key == "what") {
        out.what = val;
        for (auto& c : out.what)
          if (c == '_') c = ' ';
      }
    }
    if (!haveScale) throw ParseError(file, 1, "px_per_m", "dqmotion note without px_per_m");
    if (!haveAxes) throw ParseError(file, 1, "axes", "dqmotion note without axes");
  }
  if (!note) {
    out.px_per_m = ropt.px_per_m;
    out.axes = ropt.axes;
    out.assumptions.push_back("no dqmotion note in line 1: assumed axes " + toString(out.axes) +
                              " (Y up) and " + formatDouble(out.px_per_m) +
                              " px per metre for mm/m");
  }
}

/// Lines 2-3: the header's keys and values (every key of kHeaderKeys). Returns NumFrames and
/// NumMarkers.
std::pair<long, long> readHeader(const std::string& keyLine, const std::string& valueLine, const std::string& file,
                                 TrcFile& out) {
  const auto keys = split(keyLine, '\t');
  const auto vals = split(valueLine, '\t');
  std::map<std::string, std::string> hv;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string k(trim(keys[i]));
    if (k.empty()) continue;
    if (i >= vals.size() || trim(vals[i]).empty())
      throw ParseError(file, 3, k, "header value missing");
    hv[k] = std::string(trim(vals[i]));
  }
  for (const char* k : kHeaderKeys)
    if (!hv.count(k)) throw ParseError(file, 2, k, "header key missing");
  auto num = [&](const char* k) {
    const auto v = parseFinite(hv[k]);
    if (!v) throw ParseError(file, 3, k, "not a finite number: '" + excerpt(hv[k]) + "'");
    return *v;
  };
  auto count = [&](const char* k) {
    const double v = num(k);
    if (v < 0 || v != std::floor(v) || v > 1e9)
      throw ParseError(file, 3, k, "not a non-negative whole number: '" + excerpt(hv[k]) + "'");
    return static_cast<long>(v);
  };
  out.data.data_rate = num("DataRate");
  if (!(out.data.data_rate > 0)) throw ParseError(file, 3, "DataRate", "must be positive");
  out.camera_rate = num("CameraRate");
  out.orig_data_rate = num("OrigDataRate");
  out.orig_data_start_frame = count("OrigDataStartFrame");
  out.orig_num_frames = count("OrigNumFrames");
  const long nf = count("NumFrames");
  const long nm = count("NumMarkers");
  try {
    out.units = trcUnitsFromString(hv["Units"]);
  } catch (const std::invalid_argument& e) {
    throw ParseError(file, 3, "Units", e.what());
  }
  return {nf, nm};
}

/// Line 4: Frame# Time name \t \t name ... (nm names, 3 columns apart).
void readMarkerNames(const std::string& line, const std::string& file, long nm, TrcFile& out) {
  const auto f = split(line, '\t');
  if (f.size() < 2 || trim(f[0]) != "Frame#" || trim(f[1]) != "Time")
    throw ParseError(file, 4, "Frame#", "expected 'Frame#<tab>Time' before the marker names");
  for (std::size_t i = 2; i < f.size(); ++i) {
    const std::string n(trim(f[i]));
    if (n.empty()) continue;
    if ((i - 2) % 3 != 0)
      throw ParseError(file, 4, n, "marker name not in its column (names are 3 columns apart)");
    out.data.markers.push_back(n);
  }
  if (static_cast<long>(out.data.markers.size()) != nm)
    throw ParseError(file, 4, "NumMarkers",
                     "header says " + std::to_string(nm) + " markers, line 4 names " +
                         std::to_string(out.data.markers.size()));
}

/// Line 5: \t \t X1 Y1 Z1 ... in order.
void checkCoordinateLabels(const std::string& line, const std::string& file, long nm) {
  const auto f = split(line, '\t');
  std::size_t c = 2;
  for (long j = 1; j <= nm; ++j)
    for (const char* a : {"X", "Y", "Z"}) {
      const std::string want = a + std::to_string(j);
      if (c >= f.size() || trim(f[c]) != want)
        throw ParseError(file, 5, want, "coordinate label missing or out of order");
      ++c;
    }
}

/// One data row (line `lineNo`): Frame#, Time and nm markers; a marker missing in all three
/// coordinates (NaN or empty) is a gap; positions in the file's units, divided by k (units per
/// pixel) and from its axes into W.
void readDataRow(const std::string& line, std::size_t lineNo, const std::string& file, long nm, double k,
                 TrcFile& out) {
  auto f = split(line, '\t');
  const std::size_t want = 2 + 3 * static_cast<std::size_t>(nm);
  if (f.size() == want + 1 && trim(f.back()).empty()) f.pop_back();  // trailing tab
  if (f.size() != want)
    throw ParseError(file, lineNo, "columns",
                     "expected " + std::to_string(want) + " tab-separated fields, found " +
                         std::to_string(f.size()));
  const auto fr = parseFinite(f[0]);
  // A whole number a long holds (the cast below is undefined beyond ±2^63).
  if (!fr || *fr != std::floor(*fr) || std::abs(*fr) > 9.0e18)
    throw ParseError(file, lineNo, "Frame#", "not a frame number");
  const auto t = parseFinite(f[1]);
  if (!t) throw ParseError(file, lineNo, "Time", "not a finite number: '" + excerpt(f[1]) + "'");
  std::vector<std::optional<Vec3>> row;
  for (long j = 0; j < nm; ++j) {
    const std::size_t c = 2 + 3 * static_cast<std::size_t>(j);
    const bool e0 = isMissingCell(f[c]), e1 = isMissingCell(f[c + 1]), e2 = isMissingCell(f[c + 2]);
    if (e0 && e1 && e2) {  // three NaN (OpenSim's missing marker) or three empty cells
      row.emplace_back(std::nullopt);
      continue;
    }
    Vec3 v;
    for (int a = 0; a < 3; ++a) {
      const std::string field = std::string(1, "XYZ"[a]) + std::to_string(j + 1);
      const auto x = parseFinite(f[c + a]);
      if (!x)
        throw ParseError(file, lineNo, field,
                         isMissingCell(f[c + a]) ? "missing (empty or NaN) while the marker's other coordinates are present"
                                                : "not a finite number: '" + excerpt(trim(f[c + a])) + "'");
      v[a] = *x;
    }
    row.emplace_back(fromAxes(v / k, out.axes));
  }
  out.frame_numbers.push_back(static_cast<long>(*fr));
  out.data.times.push_back(*t);
  out.data.positions.push_back(std::move(row));
}

}  // namespace

TrcFile parseTrc(const std::string& text, const std::string& file, const TrcReadOptions& ropt) {
  const auto lines = splitLines(text);
  auto need = [&](std::size_t i, const std::string& what) -> const std::string& {
    if (i >= lines.size())
      throw ParseError(file, i + 1, what, "file ends before the " + what + " line (truncated)");
    return lines[i];
  };
  TrcFile out;
  readPathFileType(need(0, "PathFileType"), file, ropt, out);
  const auto& keyLine = need(1, "DataRate");
  const auto [nf, nm] = readHeader(keyLine, need(2, "DataRate"), file, out);
  readMarkerNames(need(3, "Frame#"), file, nm, out);
  checkCoordinateLabels(need(4, "X1"), file, nm);
  // Data rows (blank lines skipped).
  const double k = unitsPerPx(out.units, out.px_per_m);
  std::size_t li = 5;
  for (; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    if (static_cast<long>(out.data.times.size()) == nf)
      throw ParseError(file, li + 1, "NumFrames",
                       "more data rows than NumFrames = " + std::to_string(nf));
    readDataRow(lines[li], li + 1, file, nm, k, out);
  }
  if (static_cast<long>(out.data.times.size()) != nf)
    throw ParseError(file, li + 1, "NumFrames",
                     "file ends after " + std::to_string(out.data.times.size()) +
                         " data rows, header says " + std::to_string(nf) + " (truncated)");
  return out;
}

TrcFile readTrc(const std::filesystem::path& path, const TrcReadOptions& options) {
  return parseTrc(readFile(path.string()), path.string(), options);
}

}  // namespace dqm::io
