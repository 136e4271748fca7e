#include "llm/backend_factory.h"

#include <cctype>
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

bool ends_url(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' || c == ',' ||
         c == ')' || c == '>';
}

// One URL (no character of it ends_url) with its user information, query and fragment redacted.
std::string redact_url(std::string_view url) {
  const auto scheme_end = url.find("://");
  const auto authority_start = scheme_end + 3;
  auto authority_end = url.find_first_of("/?#", authority_start);
  if (authority_end == std::string_view::npos) authority_end = url.size();
  std::string out(url.substr(0, authority_start));
  const std::string_view authority = url.substr(authority_start, authority_end - authority_start);
  const auto at = authority.rfind('@');
  if (at != std::string_view::npos) {
    out += "[redacted]@";
    out += authority.substr(at + 1);
  } else {
    out += authority;
  }
  const auto secret = url.find_first_of("?#", authority_end);
  out += url.substr(authority_end, secret == std::string_view::npos ? std::string_view::npos
                                                                    : secret - authority_end);
  if (secret != std::string_view::npos) {
    const auto fragment = url.find('#', secret);
    if (fragment != secret) out += "?[redacted]";
    if (fragment != std::string_view::npos) out += "#[redacted]";
  }
  return out;
}

}  // namespace

std::string redact_urls(std::string_view text) {
  std::string out;
  std::size_t done = 0;
  for (auto mark = text.find("://"); mark != std::string_view::npos;
       mark = text.find("://", mark + 3)) {
    if (mark < done) continue;
    auto start = mark;
    while (start > done && std::isalnum(static_cast<unsigned char>(text[start - 1]))) --start;
    if (start == mark) continue;  // "://" without a scheme is not a URL
    auto end = mark + 3;
    while (end < text.size() && !ends_url(text[end])) ++end;
    out += text.substr(done, start - done);
    out += redact_url(text.substr(start, end - start));
    done = end;
  }
  out += text.substr(done);
  return out;
}

BackendSpec BackendSpec::parse(std::string_view text) {
  BackendSpec spec;
  const auto colon = text.find(':');
  spec.kind = spec_part(text.substr(0, colon));
  if (spec.kind.empty()) {
    throw std::invalid_argument("LLM spec '" + redact_urls(text) + "': no backend kind before ':'");
  }
  if (colon == std::string_view::npos) return spec;
  std::string_view rest = text.substr(colon + 1);
  while (true) {
    const auto comma = rest.find(',');
    const std::string item = spec_part(rest.substr(0, comma));
    if (!item.empty()) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) {
        throw std::invalid_argument("LLM spec '" + redact_urls(text) + "': option '" +
                                    redact_urls(item) + "' is not KEY=VALUE");
      }
      const std::string key = spec_part(std::string_view(item).substr(0, eq));
      if (key.empty()) {
        throw std::invalid_argument("LLM spec '" + redact_urls(text) + "': option '" +
                                    redact_urls(item) + "' has no key");
      }
      if (!spec.options.emplace(key, spec_part(std::string_view(item).substr(eq + 1))).second) {
        throw std::invalid_argument("LLM spec '" + redact_urls(text) + "': option '" + key +
                                    "' is given twice");
      }
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return spec;
}

std::vector<BackendSpec> parse_backend_spec_list(std::string_view text) {
  std::vector<std::string> specs;
  std::string_view rest = text;
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma), kBlanks);
    const auto eq = item.find('=');
    const auto colon = item.find(':');
    const bool option =
        eq != std::string_view::npos && (colon == std::string_view::npos || eq < colon);
    if (option) {
      if (specs.empty()) {
        throw std::invalid_argument("LLM spec list '" + redact_urls(text) +
                                    "': starts with the option '" + redact_urls(item) +
                                    "' before any KIND");
      }
      specs.back() += "," + std::string(item);
    } else if (!item.empty()) {
      specs.emplace_back(item);
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  if (specs.empty())
    throw std::invalid_argument("LLM spec list '" + redact_urls(text) + "': no spec");
  std::vector<BackendSpec> out;
  for (const auto& spec : specs) out.push_back(BackendSpec::parse(spec));
  return out;
}

std::string BackendSpec::to_display_string() const { return redact_urls(to_string()); }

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
                              redact_urls(spec_.options.at(key)) + "' is not " + expected);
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
    throw std::invalid_argument("unknown LLM backend '" + spec.kind +
                                "' (known: " + names_or_none(names()) + ")");
  }
  auto model = it->second.factory(spec);
  if (!model) throw std::logic_error("LLM backend '" + spec.kind + "': factory returned nothing");
  return model;
}

std::unique_ptr<LanguageModel> LanguageModelRegistry::create(std::string_view spec) const {
  return create(BackendSpec::parse(spec));
}

}  // namespace lipbench::llm
