#pragma once
// The shipped Environment C (the largest: three arms, two mobile robots) for the fuzz targets
// of parsers that check names against an environment.

#include "tests/fixtures/shipped_environment.h"

namespace lipbench::fuzz {

/// Environment C, built once per process.
inline const Environment& environment_c() {
  static const Environment env = lipbench::fixtures::shipped_environment("C");
  return env;
}

}  // namespace lipbench::fuzz
