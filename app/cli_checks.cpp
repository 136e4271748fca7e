#include <charconv>
#include <string>

#include "app/commands.h"

namespace lipbench::app {

CLI::Validator whole_number_in(std::int64_t min, std::int64_t max) {
  const std::string range =
      "a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [range, min, max](std::string& text) -> std::string {
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size() || value < min ||
            value > max) {
          return "must be " + range + ", got '" + text + "'";
        }
        return {};
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

CLI::Option* add_scenarios_dir_option(CLI::App& cmd, std::string& dir) {
  return cmd
      .add_option("--scenarios", dir,
                  "scenarios directory (default: $LIPBENCH_SCENARIOS, else an installed "
                  "lipbench's PREFIX/share/lipbench/scenarios, else the source tree's scenarios/)")
      ->envname("LIPBENCH_SCENARIOS");
}

}  // namespace lipbench::app
