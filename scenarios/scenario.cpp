#include "scenarios/scenario.h"

#include <algorithm>
#include <cstdlib>

#include "util/install_paths.h"

#ifndef LIPBENCH_DEFAULT_SCENARIOS_DIR
#define LIPBENCH_DEFAULT_SCENARIOS_DIR "scenarios"
#endif

namespace lipbench {

std::string default_scenarios_dir() {
  if (const char* env = std::getenv("LIPBENCH_SCENARIOS"); env && *env) return env;
  if (const auto share = installed_data_dir(); !share.empty()) {
    return (share / "scenarios").generic_string();
  }
  return LIPBENCH_DEFAULT_SCENARIOS_DIR;
}

std::string make_trial_id(const TrialIdParts& p) {
  std::string id = p.experiment + ":" + p.env + ":" + p.instruction + ":";
  if (!p.level.empty()) id += p.level + ":";
  return id + p.constraint;
}

Result<TrialIdParts> parse_trial_id(const std::string& id) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    auto colon = id.find(':', start);
    parts.push_back(id.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  bool empty = std::any_of(parts.begin(), parts.end(), [](const auto& s) { return s.empty(); });
  if ((parts.size() != 4 && parts.size() != 5) || empty) {
    return fail("malformed trial id '" + id +
                "' (expected experiment:env:instruction:constraint, e.g. exp1:A:G2-07:C3, or "
                "experiment:env:instruction:level:constraint, e.g. exp2:C:E2-07:L3:C1)");
  }
  TrialIdParts p{parts[0], parts[1], parts[2], "", parts.back()};
  if (parts.size() == 5) p.level = parts[3];
  return p;
}

}  // namespace lipbench
