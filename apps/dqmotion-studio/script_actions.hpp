// dqmotion-studio: the script language's one table of actions (Controller::scriptHelp() lists them).
// A line is split into words; the first names the action, which gets all of them. The controller
// adds its actions (controller_script.cpp); the window's shell adds its own (wait, screenshot,
// quit, the live source's; main.cpp) to the same table, and takes playback over while a live
// source is open by putting its action in front of the controller's (insert). Tests drive the
// controller's through Controller::runAction without a window.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace dqm::studio {

using ScriptWords = std::vector<std::string>;

class ScriptActions {
 public:
  using Action = std::function<void(const ScriptWords&)>;
  /// `name` does `action` (in place of what it did).
  void add(const std::string& name, Action action);
  /// `name` does `action`, which is given what `name` did until now (nothing, when it was no
  /// action) as `before`, to pass the words on to.
  void insert(const std::string& name, std::function<void(const ScriptWords&, const Action& before)> action);
  /// Runs the action words[0] names; false when there is none (or no words).
  bool run(const ScriptWords& words) const;
  bool has(const std::string& name) const { return actions_.count(name) != 0; }

 private:
  std::map<std::string, Action> actions_;
};

/// The words of a script line, without its comment (from '#').
ScriptWords scriptWords(const std::string& line);
/// std::invalid_argument "'<name>' needs N argument(s)" when `w` has fewer than n after the name.
void needArguments(const ScriptWords& w, std::size_t n);
/// A script argument as a whole int / a finite double (std::invalid_argument naming `what`).
int scriptInt(const std::string& s, const std::string& what);
double scriptDouble(const std::string& s, const std::string& what);
/// A double as scriptDouble reads it back exactly ("%.17g": round-trips a binary64).
std::string exactNumber(double v);
/// on | 1 | true | yes, off | 0 | false | no.
bool scriptOnOff(const std::string& s);

}  // namespace dqm::studio
