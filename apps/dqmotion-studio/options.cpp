#include "options.hpp"

#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "completion.hpp"

namespace dqm::studio {

std::optional<StudioOptions> parseStudioOptions(int argc, char** argv,
                                                const std::string& defaultJournal,
                                                const std::string& footer, int& exitCode) {
  StudioOptions o;
  o.journal = defaultJournal;
  std::string size;
  bool noJournal = false;
  CLI::App app{
      "dqmotion-studio: capture hand, limb and joint motion, design rational motions, see and "
      "export them.",
      "dqmotion-studio"};
  app.set_version_flag("--version", "dqmotion-studio " DQM_VERSION);
  cli::addCompletionFlag(app, "dqmotion-studio");
  app.footer(footer);
  app.get_formatter()->column_width(30);
  app.add_option(
      "FILE", o.import_file,
      "import at start (pose CSV, paper table, seed .txt, TRC, session JSON, landmark JSONL)");
  app.add_option("--landmarks", o.landmarks,
                 "landmark JSON Lines file as the source (play it, record from it)")
      ->type_name("FILE");
  app.add_option("--size", size, "window size (default 1600x1000)")
      ->type_name("WxH")
      ->check([&o](const std::string& s) {
        int w = 0, h = 0;
        char extra = 0;
        if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < 320 || h < 240)
          return std::string("--size WxH, at least 320x240");
        o.width = w;
        o.height = h;
        return std::string();
      });
  app.add_option(
         "--frame", o.frame,
         "the frame of spatial capture: camera = C (metres, origin at the camera's optical centre, "
         "x "
         "right, y up, z toward the viewer, so the subject has z < 0; placed by PnP of the "
         "tracker's "
         "world landmarks) | pixels = design §3's W (source-image pixels). Default: camera whenever the "
         "frames carry world landmarks (a camera or video the studio tracks always does; an old "
         "landmark file falls back to pixels, saying so). Planar capture is in px.")
      ->type_name("camera|pixels")
      ->check(CLI::IsMember({"camera", "pixels"}));
  auto* fov =
      app.add_option(
             "--fov", o.fov,
             "horizontal field of view of the camera, degrees (default 60: a typical laptop "
             "webcam) when there is no calibration")
          ->type_name("DEG")
          ->check([](const std::string& v) {
            std::size_t used = 0;
            double x = 0;
            try {
              x = std::stod(v, &used);
            } catch (const std::exception&) {
            }
            return used == v.size() && std::isfinite(x) && x > 0 && x < 180
                       ? std::string()
                       : "--fov " + v + ": a field of view in degrees, between 0 and 180";
          });
  app.add_option("--calibration", o.calibration,
                 "camera intrinsics from 'dqmotion calibrate' (.yaml / .json), scaled to the "
                 "source's size; a "
                 "bad file, or one for another aspect ratio, is an error in the status line")
      ->type_name("FILE")
      ->excludes(fov);
  app.add_option(
         "--script", o.script,
         "run the actions in FILE, one per UI frame, then exit (with --screenshot: save the window "
         "first); the actions are listed below")
      ->type_name("FILE");
  app.add_option("--screenshot", o.screenshot,
                 "save the window as a PNG after the script (or after the first frames)")
      ->type_name("OUT.png");
  auto* journal =
      app.add_option("--journal", o.journal,
                     "the crash journal of the recording in progress (default: the rule below)")
          ->type_name("FILE");
  app.add_flag("--no-journal", noJournal, "do not journal recordings")->excludes(journal);
  app.add_flag(
      "--trace", o.trace,
      "print 'pid N' at start and 'recorded frame F t T' for every recorded frame, flushed (tests "
      "measure what a crash loses with it)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exitCode = app.exit(e) == 0 ? 0 : 1;
    return std::nullopt;
  }
  if (noJournal) o.journal.clear();
  return o;
}

}  // namespace dqm::studio
