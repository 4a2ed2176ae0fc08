#include "recording_journal.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace dqm::studio {
namespace fs = std::filesystem;

namespace {
/// `base` + suffix, + "-2", "-3", ... until no such file exists.
fs::path freshName(const fs::path& base, const std::string& suffix) {
  std::error_code ec;
  fs::path p = base.string() + suffix;
  for (int n = 2; fs::exists(p, ec); ++n) p = base.string() + suffix + "-" + std::to_string(n);
  return p;
}
}  // namespace

RecordingJournal::RecordingJournal() = default;
RecordingJournal::~RecordingJournal() = default;

fs::path RecordingJournal::defaultPath() {
  const char* env = std::getenv("DQM_STUDIO_JOURNAL");
  if (env && *env) return fs::path(env);
  const fs::path file = fs::path("dqmotion") / "recording.dqj";
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && *state && fs::path(state).is_absolute()) return fs::path(state) / file;  // XDG base dirs
  const char* home = std::getenv("HOME");
  if (home && *home) return fs::path(home) / ".local" / "state" / file;
  return fs::temp_directory_path() / ("dqmotion-" + std::to_string(getuid())) / "recording.dqj";
}

void RecordingJournal::setPath(fs::path path) {
  path_ = std::move(path);
  scan();
}

void RecordingJournal::scan() {
  pending_.reset();
  std::error_code ec;
  if (path_.empty() || !fs::exists(path_, ec)) return;
  Recovery r;
  r.path = path_;
  try {
    const io::JournalReplay rep = io::replayJournal(path_);
    r.what = rep.meta.what;
    r.source = rep.meta.source;
    r.started = rep.meta.started;
    r.tail = io::toString(rep.tail);
    r.problem = rep.problem;
    const auto frames = rep.frames();
    r.frames = frames.size();
    r.keys = rep.keyPositions().size();
    for (std::uint32_t s = 0; s < rep.meta.streams.size(); ++s) r.poses += rep.poses(s).size();
    if (!frames.empty()) r.seconds = frames.back().t - frames.front().t;
  } catch (const std::exception& e) {
    r.readable = false;
    r.problem = e.what();
  }
  pending_ = std::move(r);
}

std::string RecordingJournal::Recovery::describe() const {
  if (!readable) return path.string() + " cannot be read (" + problem + ")";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << what << " from " << (source.empty() ? "an unnamed source" : source) << ", started " << started << ": "
    << frames << " frames (" << seconds << " s), " << poses << " poses, " << keys << " key positions";
  if (tail != "closed") s << "; the studio stopped without finishing it";
  return s.str();
}

void RecordingJournal::open(const io::JournalMeta& meta, std::string& message) {
  if (path_.empty()) return;
  moveKeptAside(message);  // never overwrite a recovered recording that is not saved yet
  failed_ = false;
  try {
    if (!path_.parent_path().empty()) fs::create_directories(path_.parent_path());
    io::JournalOptions jo;
    jo.overwrite = true;
    writer_ = std::make_unique<io::JournalWriter>(io::JournalWriter::create(path_, meta, jo));
  } catch (const std::exception& e) {
    writer_.reset();
    failed_ = true;  // whatever create() left there is removed at the stop
    message += " (no crash journal: " + std::string(e.what()) + ")";
  }
}

void RecordingJournal::append(const capture::LandmarkFrame& f, const capture::PushResult& r, std::string& message) {
  if (!writer_) return;
  try {
    writer_->append(f);
    for (const capture::AddedSample& a : r.added) {
      const io::JournalPose p{static_cast<std::uint32_t>(a.track), a.sample.t, a.sample.frame, a.sample.pose};
      if (a.key)
        writer_->append(io::JournalKeyPosition{p});
      else
        writer_->append(p);
    }
  } catch (const std::exception& e) {
    failed(e, message);
  }
}

void RecordingJournal::failed(const std::exception& e, std::string& message) {
  writer_.reset();  // its destructor swallows a second error
  failed_ = true;
  message = std::string("the crash journal failed (") + e.what() + "); recording goes on without it";
}

void RecordingJournal::close(double t, std::string& message) {
  if (!writer_) {
    if (failed_) {
      // The recording is whole in memory; the journal that failed holds a stale part of it,
      // which a later start must not offer as an unfinished recording.
      std::error_code ec;
      if (fs::is_regular_file(path_, ec)) fs::remove(path_, ec);  // never a device or folder
      failed_ = false;
      message += " (the crash journal had failed: its incomplete file was removed)";
    }
    return;
  }
  try {
    writer_->append(io::JournalEvent{t, "stop"});
    writer_->close();
  } catch (const std::exception& e) {
    message += std::string(" (journal: ") + e.what() + ")";
  }
  writer_.reset();
  std::error_code ec;
  fs::remove(path_, ec);  // a finished recording leaves no journal behind
}

void RecordingJournal::sync(std::string& message) {
  if (!writer_) return;
  try {
    writer_->sync();
  } catch (const std::exception& e) {
    failed(e, message);  // said at once; the recording goes on in memory
  }
}

void RecordingJournal::takePending(const io::JournalReplay& rep, std::string& message) {
  if (!pending_) return;
  const fs::path journal = pending_->path;
  pending_.reset();
  if (rep.tail == io::JournalTail::kCorrupt) {
    // Damaged inside: keep the whole file as it was, and make its good prefix the journal, so a
    // second crash recovers the same frames again.
    const fs::path damaged = freshName(journal, ".damaged");
    std::error_code ec;
    fs::rename(journal, damaged, ec);
    if (ec) throw std::runtime_error("cannot keep the damaged journal as " + damaged.string() + ": " + ec.message());
    fs::copy_file(damaged, journal, ec);
    if (!ec) fs::resize_file(journal, rep.valid_bytes, ec);
    message += "; the journal is damaged after byte " + std::to_string(rep.valid_bytes) + " (" +
               std::to_string(rep.dropped_bytes) + " bytes could not be read: " + rep.problem +
               "), the whole file is kept as " + damaged.string();
    if (ec) {
      fs::remove(journal, ec);
      message += " (its good part could not be copied back: save the capture now)";
      return;
    }
  }
  kept_ = journal;  // until the capture is saved, exported or discarded
  message += "; its journal is kept until you save or export the capture";
}

void RecordingJournal::releaseKept(const char* why, std::string& message) {
  if (kept_.empty()) return;
  std::error_code ec;
  fs::remove(kept_, ec);
  if (!ec) message += std::string(" (the recovered recording is ") + why + ": its journal was removed)";
  kept_.clear();
}

void RecordingJournal::moveKeptAside(std::string& message) {
  if (kept_.empty()) return;
  std::error_code ec;
  if (fs::exists(kept_, ec)) {
    const fs::path aside = freshName(kept_, ".recovered");
    fs::rename(kept_, aside, ec);
    message += ec ? " (could not move the recovered recording's journal aside: " + ec.message() + ")"
                  : " (the recovered recording, not saved, is kept in " + aside.string() + ")";
  }
  kept_.clear();
}

void RecordingJournal::discard(std::string& message) {
  if (!pending_ && !kept_.empty()) {
    std::error_code ec;
    fs::remove(kept_, ec);
    if (ec) throw std::runtime_error("cannot remove " + kept_.string() + ": " + ec.message());
    kept_.clear();
    message = "the recovered recording's journal was discarded (the capture stays open until replaced)";
    return;
  }
  if (!pending_) throw std::invalid_argument("no unfinished recording to discard");
  std::error_code ec;
  fs::remove(pending_->path, ec);
  if (ec) throw std::runtime_error("cannot remove " + pending_->path.string() + ": " + ec.message());
  message = "unfinished recording discarded";
  pending_.reset();
}

}  // namespace dqm::studio
