#include "llm/backend_factory.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "util/strings.h"

namespace lipbench::llm {
namespace {

/// What separates the parts of a spec ("kind: key=value, ...").
constexpr std::string_view kBlanks = " \t";

/// A part of a spec without surrounding blanks.
std::string spec_part(std::string_view s) { return std::string(trim(s, kBlanks)); }

/// The names joined by ", ", or "none".
std::string names_or_none(const std::vector<std::string>& items) {
  return items.empty() ? "none" : join(items);
}

}  // namespace

BackendSpec BackendSpec::parse(std::string_view text) {
  BackendSpec spec;
  const auto colon = text.find(':');
  spec.kind = spec_part(text.substr(0, colon));
  if (spec.kind.empty()) {
    throw std::invalid_argument("LLM spec '" + std::string(text) + "': no backend kind before ':'");
  }
  if (colon == std::string_view::npos) return spec;
  std::string_view rest = text.substr(colon + 1);
  while (true) {
    const auto comma = rest.find(',');
    const std::string item = spec_part(rest.substr(0, comma));
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) {
        throw std::invalid_argument("LLM spec '" + std::string(text) + "': option '" + item +
                                    "' is not KEY=VALUE");
      }
      const std::string key = spec_part(std::string_view(item).substr(0, eq));
      if (key.empty()) {
        throw std::invalid_argument("LLM spec '" + std::string(text) + "': option '" + item +
                                    "' has no key");
      }
      if (!spec.options.emplace(key, spec_part(std::string_view(item).substr(eq + 1))).second) {
        throw std::invalid_argument("LLM spec '" + std::string(text) + "': option '" + key +
                                    "' is given twice");
      }
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return spec;
}

std::string BackendSpec::to_string() const {
  std::string s = kind;
  char sep = ':';
  for (const auto& [k, v] : options) {
    s += sep;
    s += k + "=" + v;
    sep = ',';
  }
  return s;
}

std::optional<std::string> SpecOptions::find(const std::string& key) {
  known_.insert(key);
  const auto it = spec_.options.find(key);
  if (it == spec_.options.end()) return std::nullopt;
  return it->second;
}

std::string SpecOptions::get_string(const std::string& key, const std::string& fallback) {
  return find(key).value_or(fallback);
}

std::string SpecOptions::require_string(const std::string& key, const std::string& hint) {
  auto value = find(key);
  if (!value || value->empty()) {
    throw std::invalid_argument("LLM backend " + spec_.kind + ": option '" + key + "' is required" +
                                (hint.empty() ? "" : " (" + hint + ")"));
  }
  return *value;
}

void SpecOptions::bad(const std::string& key, const std::string& expected) const {
  throw std::invalid_argument("LLM backend " + spec_.kind + ": option " + key + "='" +
                              spec_.options.at(key) + "' is not " + expected);
}

double SpecOptions::get_double(const std::string& key, double fallback) {
  auto value = find(key);
  if (!value) return fallback;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(value->c_str(), &end);
  if (value->empty() || end != value->c_str() + value->size() || errno != 0 || !std::isfinite(d)) {
    bad(key, "a number");
  }
  return d;
}

long long SpecOptions::get_int(const std::string& key, long long fallback) {
  auto value = find(key);
  if (!value) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(value->c_str(), &end, 10);
  if (value->empty() || end != value->c_str() + value->size() || errno != 0) bad(key, "an integer");
  return i;
}

bool SpecOptions::get_bool(const std::string& key, bool fallback) {
  auto value = find(key);
  if (!value) return fallback;
  if (*value == "true" || *value == "1" || *value == "yes" || *value == "on") return true;
  if (*value == "false" || *value == "0" || *value == "no" || *value == "off") return false;
  bad(key, "a boolean (true/false)");
}

void SpecOptions::finish() const {
  std::vector<std::string> unknown;
  for (const auto& [k, v] : spec_.options) {
    if (!known_.count(k)) unknown.push_back(k);
  }
  if (unknown.empty()) return;
  throw std::invalid_argument("LLM backend " + spec_.kind + ": unknown option" +
                              (unknown.size() > 1 ? "s " : " ") + names_or_none(unknown) +
                              " (known: " + names_or_none({known_.begin(), known_.end()}) + ")");
}

void LanguageModelRegistry::register_backend(std::string name, std::string description,
                                             BackendFactory factory) {
  if (name.empty()) throw std::invalid_argument("LLM backend registration: empty name");
  if (!factory) throw std::invalid_argument("LLM backend registration: no factory for " + name);
  if (backends_.count(name)) {
    throw std::invalid_argument("LLM backend '" + name + "' is registered twice");
  }
  backends_.emplace(std::move(name), Entry{std::move(description), std::move(factory)});
}

bool LanguageModelRegistry::contains(std::string_view name) const {
  return backends_.find(name) != backends_.end();
}

std::vector<std::string> LanguageModelRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : backends_) out.push_back(k);
  return out;
}

const std::string& LanguageModelRegistry::description(std::string_view name) const {
  const auto it = backends_.find(name);
  if (it == backends_.end())
    throw std::out_of_range("unknown LLM backend '" + std::string(name) + "'");
  return it->second.description;
}

std::unique_ptr<LanguageModel> LanguageModelRegistry::create(const BackendSpec& spec) const {
  const auto it = backends_.find(spec.kind);
  if (it == backends_.end()) {
    throw std::invalid_argument("unknown LLM backend '" + spec.kind + "' (known: " + names_or_none(names()) +
                                ")");
  }
  auto model = it->second.factory(spec);
  if (!model) throw std::logic_error("LLM backend '" + spec.kind + "': factory returned nothing");
  return model;
}

std::unique_ptr<LanguageModel> LanguageModelRegistry::create(std::string_view spec) const {
  return create(BackendSpec::parse(spec));
}

}  // namespace lipbench::llm
