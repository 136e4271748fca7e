#pragma once
// Backend specifications ("openai:model=gpt-4,score=echo", "reference:name_noise=0.1,seed=7") and
// the registry that turns them into LanguageModel objects. Each backend registers itself through
// an explicit `register_*_backend(LanguageModelRegistry&)` function; there is no global registry.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "llm/language_model.h"

namespace lipbench::llm {

/// A parsed backend specification: `KIND[:KEY=VALUE[,KEY=VALUE...]]`. Keys are unique; values
/// may contain '=' and ':' but not ','.
struct BackendSpec {
  std::string kind;
  std::map<std::string, std::string> options;

  /// Parses a specification; throws std::invalid_argument naming the fault (empty kind, an item
  /// without '=', an empty or repeated key).
  static BackendSpec parse(std::string_view spec);

  /// The specification as text, options in key order; parse(to_string()) == *this.
  std::string to_string() const;

  /// The specification as text to write or show (manifests, logs, messages): to_string() with
  /// the secrets of every URL in it redacted (see redact_urls). Not parseable back into a
  /// working spec when a URL carried a secret.
  std::string to_display_string() const;

  bool operator==(const BackendSpec&) const = default;
};

/// Parses a comma-separated list of specifications
/// ("reference:profile=a,edge_drop=0,openai:model=x"): an item that has '=' before any ':' (or '='
/// and no ':') is one more option of the spec before it, any other item starts a new spec. Throws
/// std::invalid_argument as parse does, and for an empty list or a list that starts with an option.
std::vector<BackendSpec> parse_backend_spec_list(std::string_view text);

/// `text` with every URL in it ("scheme://...", up to whitespace, a quote, ',', ')' or '>')
/// stripped of its secrets: the user information becomes "[redacted]@" and a query string or
/// fragment "?[redacted]" / "#[redacted]". Scheme, host, port and path are kept. Text without
/// URLs is returned unchanged.
std::string redact_urls(std::string_view text);

/// Typed, checked access to a spec's options for a backend factory. Every getter marks its key
/// as known; `finish()` rejects options that no getter asked for. Errors are
/// std::invalid_argument naming the backend, the option and the expected form.
class SpecOptions {
 public:
  explicit SpecOptions(const BackendSpec& spec) : spec_(spec) {}

  /// The value of `key`, nullopt when absent.
  std::optional<std::string> find(const std::string& key);
  /// The value of `key`, `fallback` when absent.
  std::string get_string(const std::string& key, const std::string& fallback);
  /// The value of a required key; throws when absent, with `hint` appended to the message.
  std::string require_string(const std::string& key, const std::string& hint = "");
  /// A floating-point value.
  double get_double(const std::string& key, double fallback);
  /// An integer value.
  long long get_int(const std::string& key, long long fallback);
  /// A boolean value: true/false, 1/0, yes/no, on/off.
  bool get_bool(const std::string& key, bool fallback);
  /// Throws when the spec has options that were not read, listing the known ones.
  void finish() const;

 private:
  [[noreturn]] void bad(const std::string& key, const std::string& expected) const;
  const BackendSpec& spec_;
  std::set<std::string> known_;
};

/// Makes a backend from its spec; throws std::invalid_argument for a configuration error.
using BackendFactory = std::function<std::unique_ptr<LanguageModel>(const BackendSpec&)>;

/// The backends a program knows, by kind.
class LanguageModelRegistry {
 public:
  /// Adds a backend; throws std::invalid_argument when the name is empty or taken.
  void register_backend(std::string name, std::string description, BackendFactory factory);

  /// True when a backend of this kind is registered.
  bool contains(std::string_view name) const;

  /// Registered kinds, sorted.
  std::vector<std::string> names() const;

  /// The one-line description given at registration; throws std::out_of_range when unknown.
  const std::string& description(std::string_view name) const;

  /// Makes a backend. Throws std::invalid_argument "unknown LLM backend 'x' (known: ...)" for an
  /// unregistered kind, and whatever the factory throws for bad options.
  std::unique_ptr<LanguageModel> create(const BackendSpec& spec) const;
  /// Parses `spec` and makes the backend.
  std::unique_ptr<LanguageModel> create(std::string_view spec) const;

 private:
  struct Entry {
    std::string description;
    BackendFactory factory;
  };
  std::map<std::string, Entry, std::less<>> backends_;
};

}  // namespace lipbench::llm
