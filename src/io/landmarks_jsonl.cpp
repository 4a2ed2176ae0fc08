// Landmark JSON Lines (design §7): strict reader, exact writer.
#include "dqm/io/landmarks_jsonl.hpp"

#include <unistd.h>

#include <ext/stdio_filebuf.h>  // libstdc++: a buffered streambuf on standard input's descriptor

#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {

namespace {
using nlohmann::json;
using capture::LandmarkFrame;

struct Where {
  const std::string& file;
  std::size_t line;
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw ParseError(file, line, field, msg);
  }
};

const json& member(const json& obj, const char* key, const Where& w) {
  const auto it = obj.find(key);
  if (it == obj.end()) w.fail(key, "missing");
  return *it;
}

double number(const json& v, const std::string& field, const Where& w) {
  if (!v.is_number()) w.fail(field, "not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) w.fail(field, "not a finite number");
  return d;
}

std::int64_t integer(const json& v, const std::string& field, std::int64_t min, std::int64_t max,
                     const Where& w) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(max)) w.fail(field, "too large");
    if (static_cast<std::int64_t>(u) < min) w.fail(field, "must be >= " + std::to_string(min));
    return static_cast<std::int64_t>(u);
  }
  if (!v.is_number_integer()) w.fail(field, "not an integer");
  const auto i = v.get<std::int64_t>();
  if (i < min) w.fail(field, "must be >= " + std::to_string(min));
  if (i > max) w.fail(field, "too large");
  return i;
}

// An array of `n` arrays of `m` finite numbers, written into out(i, j).
template <class Out>
void table(const json& v, const std::string& name, std::size_t n, std::size_t m, const Where& w,
           Out out) {
  if (!v.is_array()) w.fail(name, "must be an array of " + std::to_string(n) + " landmarks or null");
  if (v.size() != n)
    w.fail(name, "has " + std::to_string(v.size()) + " landmarks, expected " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    const json& row = v[i];
    const std::string f = name + "[" + std::to_string(i) + "]";
    if (!row.is_array()) w.fail(f, "must be an array of " + std::to_string(m) + " numbers");
    if (row.size() != m)
      w.fail(f, "has " + std::to_string(row.size()) + " values, expected " + std::to_string(m));
    for (std::size_t j = 0; j < m; ++j) out(i, j, number(row[j], f + "[" + std::to_string(j) + "]", w));
  }
}

std::optional<capture::HandLandmarks> hand(const json& v, const char* name, const Where& w) {
  if (v.is_null()) return std::nullopt;
  capture::HandLandmarks h;
  table(v, name, capture::hand::kCount, 3, w, [&](std::size_t i, std::size_t j, double d) {
    (j == 0 ? h[i].x : j == 1 ? h[i].y : h[i].z) = d;
  });
  return h;
}

// An optional world-landmark key (issue 12): absent or null = none; otherwise n x 3 finite
// metres, allowed only beside its part (`part_present`).
template <std::size_t N>
std::optional<std::array<capture::WorldLandmark, N>> world(const json& obj, const char* name,
                                                           bool part_present, const char* part,
                                                           const Where& w) {
  const auto it = obj.find(name);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  if (!part_present) w.fail(name, std::string("given without ") + part + " (" + part + " is null)");
  std::array<capture::WorldLandmark, N> out;
  table(*it, name, N, 3, w, [&](std::size_t i, std::size_t j, double d) {
    (j == 0 ? out[i].x : j == 1 ? out[i].y : out[i].z) = d;
  });
  return out;
}

void appendNumber(std::string& s, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("landmark JSONL: cannot write a non-finite value");
  s += formatDouble(v);
}

void appendHand(std::string& s, const std::optional<capture::HandLandmarks>& h) {
  if (!h) {
    s += "null";
    return;
  }
  s += '[';
  for (std::size_t i = 0; i < h->size(); ++i) {
    if (i) s += ',';
    s += '[';
    appendNumber(s, (*h)[i].x);
    s += ',';
    appendNumber(s, (*h)[i].y);
    s += ',';
    appendNumber(s, (*h)[i].z);
    s += ']';
  }
  s += ']';
}

// `,"name":[[x,y,z],...]` when `lms` holds a value; nothing when it does not (so a frame without
// world landmarks is written exactly as before they existed).
template <std::size_t N>
void appendWorld(std::string& s, const char* name,
                 const std::optional<std::array<capture::WorldLandmark, N>>& lms, bool part_present,
                 const char* part) {
  if (!lms) return;
  if (!part_present)
    throw std::invalid_argument(std::string("landmark JSONL: ") + name + " without " + part +
                                " cannot be written");
  s += ",\"";
  s += name;
  s += "\":[";
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ',';
    s += '[';
    appendNumber(s, (*lms)[i].x);
    s += ',';
    appendNumber(s, (*lms)[i].y);
    s += ',';
    appendNumber(s, (*lms)[i].z);
    s += ']';
  }
  s += ']';
}

// Strip one trailing '\r' (CRLF files).
std::string_view chomp(std::string_view s) {
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

void checkTime(const LandmarkFrame& f, bool& have, double& last, const Where& w) {
  if (have && f.t < last)
    w.fail("t", "time goes backwards (" + formatDouble(f.t) + " after " + formatDouble(last) + ")");
  have = true;
  last = f.t;
}
}  // namespace

LandmarkFrame parseLandmarkLine(std::string_view text, const std::string& file, std::size_t line) {
  const Where w{file, line};
  text = chomp(text);
  if (text.find_first_not_of(" \t") == std::string_view::npos) w.fail("", "empty line");
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    w.fail("", "not valid JSON (" + excerpt(e.what(), 200) + ")");
  } catch (const json::exception& e) {  // e.g. 1e400: number overflow (not finite)
    w.fail("", "not a finite number (" + excerpt(e.what(), 200) + ")");
  }
  if (!j.is_object()) w.fail("", "a landmark frame must be a JSON object");
  LandmarkFrame f;
  f.t = number(member(j, "t", w), "t", w);
  f.frame = integer(member(j, "frame", w), "frame", 0, std::numeric_limits<std::int64_t>::max(), w);
  f.width = static_cast<int>(
      integer(member(j, "width", w), "width", 1, std::numeric_limits<int>::max(), w));
  f.height = static_cast<int>(
      integer(member(j, "height", w), "height", 1, std::numeric_limits<int>::max(), w));
  const json& pose = member(j, "pose", w);
  if (!pose.is_null()) {
    capture::PoseLandmarks p;
    table(pose, "pose", capture::pose::kCount, 4, w, [&](std::size_t i, std::size_t k, double d) {
      (k == 0 ? p[i].x : k == 1 ? p[i].y : k == 2 ? p[i].z : p[i].visibility) = d;
    });
    f.pose = p;
  }
  f.left_hand = hand(member(j, "left_hand", w), "left_hand", w);
  f.right_hand = hand(member(j, "right_hand", w), "right_hand", w);
  f.pose_world = world<capture::pose::kCount>(j, "pose_world", f.pose.has_value(), "pose", w);
  f.left_hand_world =
      world<capture::hand::kCount>(j, "left_hand_world", f.left_hand.has_value(), "left_hand", w);
  f.right_hand_world = world<capture::hand::kCount>(j, "right_hand_world", f.right_hand.has_value(),
                                                    "right_hand", w);
  return f;
}

std::string formatLandmarkLine(const LandmarkFrame& f) {
  std::string s;
  s.reserve(f.pose_world || f.left_hand_world || f.right_hand_world ? 12000 : 6000);
  s += "{\"t\":";
  appendNumber(s, f.t);
  s += ",\"frame\":" + std::to_string(f.frame);
  s += ",\"width\":" + std::to_string(f.width);
  s += ",\"height\":" + std::to_string(f.height);
  s += ",\"pose\":";
  if (!f.pose) {
    s += "null";
  } else {
    s += '[';
    for (std::size_t i = 0; i < f.pose->size(); ++i) {
      const auto& l = (*f.pose)[i];
      if (i) s += ',';
      s += '[';
      appendNumber(s, l.x);
      s += ',';
      appendNumber(s, l.y);
      s += ',';
      appendNumber(s, l.z);
      s += ',';
      appendNumber(s, l.visibility);
      s += ']';
    }
    s += ']';
  }
  s += ",\"left_hand\":";
  appendHand(s, f.left_hand);
  s += ",\"right_hand\":";
  appendHand(s, f.right_hand);
  appendWorld(s, "pose_world", f.pose_world, f.pose.has_value(), "pose");
  appendWorld(s, "left_hand_world", f.left_hand_world, f.left_hand.has_value(), "left_hand");
  appendWorld(s, "right_hand_world", f.right_hand_world, f.right_hand.has_value(), "right_hand");
  s += '}';
  return s;
}

std::vector<LandmarkFrame> parseLandmarksJsonl(std::string_view text, const std::string& file) {
  std::vector<LandmarkFrame> out;
  bool have = false;
  double last = 0;
  std::size_t line = 0, pos = 0;
  while (pos < text.size()) {
    ++line;
    const std::size_t nl = text.find('\n', pos);
    const bool terminated = nl != std::string_view::npos;
    const std::string_view l = text.substr(pos, terminated ? nl - pos : std::string_view::npos);
    pos = terminated ? nl + 1 : text.size();
    if (!terminated && !json::accept(chomp(l)))
      throw ParseError(file, line, "", "truncated last line (file ends mid-record)");
    out.push_back(parseLandmarkLine(l, file, line));
    checkTime(out.back(), have, last, Where{file, line});
  }
  return out;
}

std::vector<LandmarkFrame> readLandmarksJsonl(const std::string& path) {
  LandmarkJsonlReader r(path);
  std::vector<LandmarkFrame> out;
  while (auto f = r.next()) out.push_back(std::move(*f));
  return out;
}

void writeLandmarksJsonl(const std::string& path, std::span<const LandmarkFrame> frames) {
  LandmarkJsonlWriter w(path);
  for (const auto& f : frames) w.write(f);
  w.close();
}

LandmarkJsonlReader::LandmarkJsonlReader(const std::string& path, const InputLimits& limits)
    : path_(inputName(path)), limits_(limits) {
  if (isStdinName(path)) {
    const int fd = ::dup(STDIN_FILENO);  // the buffer closes its descriptor: never stdin itself
    if (fd < 0) throw ParseError(path_, 0, "", "cannot read standard input");
    in_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(fd, std::ios::in | std::ios::binary);
  } else {
    auto f = std::make_unique<std::filebuf>();
    if (!f->open(path, std::ios::in | std::ios::binary)) throw ParseError(path, 0, "", "cannot open");
    in_ = std::move(f);
  }
}

std::optional<LandmarkFrame> LandmarkJsonlReader::next() {
  // one line, bounded: never more than limits_.max_line bytes held (issue 19 item 5)
  std::string text;
  std::streambuf* sb = in_.get();
  bool terminated = false, any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    any = true;
    if (++bytes_ > limits_.max_bytes) throwInputTooLarge(path_, limits_.max_bytes);
    if (c == '\n') {
      terminated = true;
      break;
    }
    if (text.size() >= limits_.max_line) throwLineTooLong(path_, line_ + 1, limits_.max_line);
    text.push_back(static_cast<char>(c));
  }
  if (!any) return std::nullopt;
  ++line_;
  if (!terminated && !json::accept(chomp(text)))
    throw ParseError(path_, line_, "", "truncated last line (file ends mid-record)");
  LandmarkFrame f = parseLandmarkLine(text, path_, line_);
  checkTime(f, have_t_, last_t_, Where{path_, line_});
  return f;
}

LandmarkJsonlWriter::LandmarkJsonlWriter(const std::string& path)
    : path_(path), exceptions_(std::uncaught_exceptions()) {
  try {
    file_ = std::make_unique<AtomicFile>(path);
    file_->stream();
  } catch (const OutputBusy&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot open for writing (" + e.what() + ")");
  }
}

LandmarkJsonlWriter::~LandmarkJsonlWriter() {
  if (!file_ || file_->committed()) return;
  if (std::uncaught_exceptions() > exceptions_) return;  // unwinding: the temporary goes
  try {
    file_->commit();
  } catch (...) {  // no throwing from a destructor; close() reports this
  }
}

void LandmarkJsonlWriter::write(const LandmarkFrame& f) {
  const std::string line = formatLandmarkLine(f);  // throws before anything is written
  std::ostream& out = file_->stream();
  out << line << '\n';
  if (!out) throw std::runtime_error(path_ + ": write failed");
  ++count_;
}

void LandmarkJsonlWriter::flush() {
  std::ostream& out = file_->stream();
  out.flush();
  if (!out) throw std::runtime_error(path_ + ": write failed");
}

void LandmarkJsonlWriter::close() {
  if (file_->committed()) return;
  flush();
  file_->commit();
}

}  // namespace dqm::io
