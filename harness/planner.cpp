#include "harness/planner.h"

#include <stdexcept>

namespace lipbench {

void PlannerRegistry::add(PlannerInfo info, PlannerFactory factory) {
  if (info.name.empty()) throw std::invalid_argument("a planner needs a name");
  if (planners_.count(info.name)) {
    throw std::invalid_argument("planner '" + info.name + "' is already registered");
  }
  std::string name = info.name;
  planners_.emplace(std::move(name), Entry{std::move(info), std::move(factory)});
}

void PlannerRegistry::merge(PlannerRegistry&& other) {
  for (const auto& [name, entry] : other.planners_) {
    if (planners_.count(name)) {
      throw std::invalid_argument("planner '" + name + "' is already registered");
    }
  }
  planners_.merge(other.planners_);
}

bool PlannerRegistry::contains(const std::string& name) const { return planners_.count(name) > 0; }

std::vector<PlannerInfo> PlannerRegistry::list() const {
  std::vector<PlannerInfo> infos;
  for (const auto& [name, entry] : planners_) infos.push_back(entry.info);
  return infos;
}

const PlannerInfo& PlannerRegistry::info(const std::string& name) const {
  auto it = planners_.find(name);
  if (it == planners_.end()) {
    std::string known;
    for (const auto& [n, e] : planners_) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown planner '" + name + "' (known: " + known + ")");
  }
  return it->second.info;
}

std::unique_ptr<Planner> PlannerRegistry::create(const std::string& name,
                                                 const PlannerParams& params) const {
  const PlannerInfo& planner = info(name);
  PlannerParams complete;
  for (const auto& p : planner.parameters) complete[p.name] = p.default_value;
  for (const auto& [key, value] : params) {
    if (!complete.count(key)) {
      std::string known;
      for (const auto& p : planner.parameters) known += (known.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument("planner '" + name + "' has no parameter '" + key +
                                  "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    complete[key] = value;
  }
  return planners_.at(name).factory(complete);
}

const std::string& param_string(const PlannerParams& params, const std::string& name) {
  auto it = params.find(name);
  if (it == params.end()) throw std::invalid_argument("missing planner parameter '" + name + "'");
  return it->second;
}

double param_double(const PlannerParams& params, const std::string& name) {
  const std::string& text = param_string(params, name);
  try {
    std::size_t used = 0;
    double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("planner parameter " + name + "=" + text + ": expected a number");
}

long param_int(const PlannerParams& params, const std::string& name) {
  const std::string& text = param_string(params, name);
  try {
    std::size_t used = 0;
    long value = std::stol(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("planner parameter " + name + "=" + text +
                              ": expected a whole number");
}

bool param_bool(const PlannerParams& params, const std::string& name) {
  const std::string& text = param_string(params, name);
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw std::invalid_argument("planner parameter " + name + "=" + text +
                              ": expected true or false");
}

}  // namespace lipbench
