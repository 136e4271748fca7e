#include "harness/plugin.h"

#include <dlfcn.h>

#include <array>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "harness/plugin_api.h"

namespace lipbench {

namespace {

std::string last_dl_error() {
  const char* message = dlerror();
  return message ? message : "unknown dynamic-loader error";
}

}  // namespace

Result<LoadedPlugin> load_planner_plugin(const std::string& path, PlannerRegistry& registry) {
  const std::string where = "plugin " + path + ": ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return fail(where +
                (std::filesystem::exists(path, ec) ? "is not a regular file" : "no such file"));
  }
  // dlopen searches the library path for a name without a slash; a plugin is always a file.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  // RTLD_NODELETE: the library stays mapped after dlclose, so the factories it registered and the
  // planners they make remain valid for the life of the process.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!handle) return fail(where + "cannot be loaded: " + last_dl_error());
  struct Closer {
    void* handle;
    ~Closer() { dlclose(handle); }
  } closer{handle};

  dlerror();
  auto version =
      reinterpret_cast<PluginVersionFunction>(dlsym(handle, LIPBENCH_PLUGIN_VERSION_FUNCTION));
  if (!version) {
    return fail(where + "is not a lipbench planner plugin: it does not export " +
                LIPBENCH_PLUGIN_VERSION_FUNCTION +
                " (define the plugin with LIPBENCH_PLANNER_PLUGIN from harness/plugin_api.h)");
  }
  const int plugin_version = version();
  if (plugin_version != LIPBENCH_PLUGIN_API_VERSION) {
    return fail(where + "was built for planner plugin API version " +
                std::to_string(plugin_version) + ", but this lipbench has version " +
                std::to_string(LIPBENCH_PLUGIN_API_VERSION) +
                "; rebuild it against this lipbench's installed headers");
  }
  auto entry = reinterpret_cast<PluginEntryPoint>(dlsym(handle, LIPBENCH_PLUGIN_ENTRY_POINT));
  if (!entry) {
    return fail(where + "is not a lipbench planner plugin: it does not export the entry point " +
                LIPBENCH_PLUGIN_ENTRY_POINT +
                " (define the plugin with LIPBENCH_PLANNER_PLUGIN from harness/plugin_api.h)");
  }

  PlannerRegistry added;
  std::array<char, 1024> error{};
  if (entry(&added, error.data(), error.size()) != 0) {
    error.back() = '\0';
    return fail(where + LIPBENCH_PLUGIN_ENTRY_POINT + " failed: " +
                (error[0] ? std::string(error.data()) : std::string("no reason given")));
  }
  LoadedPlugin loaded{path, {}};
  for (const auto& info : added.list()) loaded.planners.push_back(info.name);
  if (loaded.planners.empty()) return fail(where + "registered no planner");
  try {
    registry.merge(std::move(added));
  } catch (const std::invalid_argument& e) {
    return fail(where + e.what() + " (by lipbench or an earlier plugin)");
  }
  return loaded;
}

}  // namespace lipbench
