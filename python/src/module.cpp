// dqmotion Python bindings: the extension module _dqmotion (re-exported by python/dqmotion).
// C++ errors become Python exceptions carrying the C++ message (issue 16 item 3):
//   bad input (std::invalid_argument, std::domain_error incl. dqm::DegeneratePose, std::out_of_range,
//   vision::MediaError)                              -> dqmotion.InputError (a ValueError)
//   a malformed file (dqm::io::ParseError)           -> dqmotion.ParseError (an InputError) with
//                                                       .file, .line (1-based; 0 = whole file), .field
//   a file that cannot be opened, read or written, a missing input, a busy output
//                                                    -> dqmotion.FileError (an OSError)
//   any other std::runtime_error                     -> RuntimeError
#include <cstring>
#include <filesystem>
#include <string_view>

#include "common.hpp"
#include "dqm/io/error.hpp"

namespace dqm::py_bind {
namespace {

bool has(std::string_view msg, std::initializer_list<std::string_view> words) {
  for (std::string_view w : words)
    if (msg.find(w) != std::string_view::npos) return true;
  return false;
}
/// A reader's whole-file error that is about opening, not content.
bool cannotOpen(std::string_view msg) { return has(msg, {"cannot open", "cannot read", "No such file"}); }
/// vision::MediaError (an invalid_argument) for an input that is not there.
bool missingInput(std::string_view msg) { return has(msg, {"no such file", "No such file"}); }
/// io's runtime errors: atomic_file.cpp's "cannot create/write/replace/move/lock ...", a busy
/// output, a failed write.
bool fileProblem(std::string_view msg) {
  return has(msg, {"cannot ", "write failed", "failed", "another writer", "No such file", "Permission denied"});
}

}  // namespace
}  // namespace dqm::py_bind

PYBIND11_MODULE(_dqmotion, m) {
  namespace py = pybind11;
  using namespace dqm::py_bind;
  m.doc() = "dqmotion's C++ core (geometry, motion design, capture, file formats, tracking). "
            "Use the dqmotion package, which documents and re-exports it.";

  static py::exception<std::invalid_argument> inputError(m, "InputError", PyExc_ValueError);
  static py::exception<dqm::io::ParseError> parseError(m, "ParseError", inputError.ptr());
  static py::exception<std::ios_base::failure> fileError(m, "FileError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dqm::io::ParseError& e) {
      if (e.line() == 0 && cannotOpen(e.what())) {
        fileError(e.what());
        return;
      }
      py::object inst = py::handle(parseError.ptr())(e.what());
      inst.attr("file") = e.file();
      inst.attr("line") = e.line();
      inst.attr("field") = e.field();
      PyErr_SetObject(parseError.ptr(), inst.ptr());
    } catch (const std::filesystem::filesystem_error& e) {
      fileError(e.what());
    } catch (const std::ios_base::failure& e) {
      fileError(e.what());
    } catch (const std::invalid_argument& e) {
      // vision::MediaError is one: a missing input is a file problem, a bad one bad input
      if (missingInput(e.what())) fileError(e.what());
      else inputError(e.what());
    } catch (const std::domain_error& e) {
      inputError(e.what());
    } catch (const std::out_of_range& e) {
      inputError(e.what());
    } catch (const std::length_error& e) {
      inputError(e.what());
    } catch (const std::runtime_error& e) {
      if (has(e.what(), {"the extension must be"})) inputError(e.what());  // a name no writer takes
      else if (fileProblem(e.what())) fileError(e.what());
      else PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  bindGeometry(m);
  bindMotion(m);
  bindCapture(m);
  bindIo(m);
  bindTrack(m);
#ifdef DQM_HAVE_VISION
  m.attr("HAVE_TRACKER") = true;
#else
  m.attr("HAVE_TRACKER") = false;
#endif
}
