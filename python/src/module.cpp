// dqmotion Python bindings: the extension module _dqmotion (re-exported by python/dqmotion).
// C++ errors become Python exceptions carrying the C++ message (issue 16 item 3):
//   bad input (std::invalid_argument, std::domain_error incl. dqm::DegeneratePose, std::out_of_range,
//   vision::MediaError)                              -> dqmotion.InputError (a ValueError)
//   a malformed file (dqm::io::ParseError)           -> dqmotion.ParseError (an InputError) with
//                                                       .file, .line (1-based; 0 = whole file), .field
//   a file that cannot be opened, read or written    -> dqmotion.FileError (an OSError)
#include <cstring>
#include <filesystem>
#include <string_view>

#include "common.hpp"
#include "dqm/io/error.hpp"

namespace dqm::py_bind {
namespace {

bool isFileProblem(std::string_view msg) {
  for (std::string_view k : {"cannot open", "no such file", "No such file", "cannot write", "write failed",
                             "cannot rename", "cannot create", "Permission denied", "permission denied"})
    if (msg.find(k) != std::string_view::npos) return true;
  return false;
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
      if (e.line() == 0 && isFileProblem(e.what())) {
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
      if (isFileProblem(e.what())) fileError(e.what());
      else inputError(e.what());
    } catch (const std::domain_error& e) {
      inputError(e.what());
    } catch (const std::out_of_range& e) {
      inputError(e.what());
    } catch (const std::length_error& e) {
      inputError(e.what());
    } catch (const std::runtime_error& e) {
      if (isFileProblem(e.what())) fileError(e.what());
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
