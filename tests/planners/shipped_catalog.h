#pragma once
// The shipped scenario catalog, loaded once per test program.

#include <stdexcept>

#include "scenarios/scenario.h"

namespace lipbench::test {

/// The catalog of the default scenarios directory; throws std::runtime_error when it does not load.
inline const ScenarioCatalog& shipped_catalog() {
  static const ScenarioCatalog loaded = [] {
    auto c = ScenarioCatalog::load(default_scenarios_dir());
    if (!c) throw std::runtime_error(c.error().message);
    return std::move(*c);
  }();
  return loaded;
}

}  // namespace lipbench::test
