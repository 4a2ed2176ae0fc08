#include "script_actions.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace dqm::studio {

void ScriptActions::add(const std::string& name, Action action) { actions_[name] = std::move(action); }

void ScriptActions::insert(const std::string& name,
                           std::function<void(const ScriptWords&, const Action& before)> action) {
  Action before = has(name) ? actions_[name] : Action([](const ScriptWords&) {});
  actions_[name] = [action = std::move(action), before = std::move(before)](const ScriptWords& w) { action(w, before); };
}

bool ScriptActions::run(const ScriptWords& words) const {
  if (words.empty()) return false;
  const auto it = actions_.find(words.front());
  if (it == actions_.end()) return false;
  it->second(words);
  return true;
}

ScriptWords scriptWords(const std::string& rawLine) {
  std::string line = rawLine;
  if (const auto hash = line.find('#'); hash != std::string::npos) line = line.substr(0, hash);
  std::istringstream in(line);
  ScriptWords out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

void needArguments(const ScriptWords& w, std::size_t n) {
  if (w.size() < n + 1)
    throw std::invalid_argument("'" + (w.empty() ? std::string() : w[0]) + "' needs " + std::to_string(n) +
                                " argument(s)");
}

int scriptInt(const std::string& s, const std::string& what) {
  try {
    std::size_t used = 0;
    const int v = std::stoi(s, &used);
    if (used != s.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(what + ": '" + s + "' is not an integer");
  }
}

std::string exactNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // round-trips a binary64
  return buf;
}

double scriptDouble(const std::string& s, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(what + ": '" + s + "' is not a number");
  }
}

bool scriptOnOff(const std::string& s) {
  if (s == "on" || s == "1" || s == "true" || s == "yes") return true;
  if (s == "off" || s == "0" || s == "false" || s == "no") return false;
  throw std::invalid_argument("expected on or off, got '" + s + "'");
}

}  // namespace dqm::studio
