#include "scenarios/json_reader.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/text_file.h"

namespace lipbench::scenario_detail {

namespace fs = std::filesystem;

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const char* type_name(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

void Reader::error(const std::string& path, const std::string& message) {
  errors_.push_back(file_ + ": " + (path.empty() ? "" : path + ": ") + message);
}

void Reader::known_fields(const json& j, const std::string& path,
                          const std::set<std::string>& allowed) {
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (!allowed.count(key)) error(child_path(path, key), "unknown field '" + key + "'");
  }
}

const json* Reader::field(const json& j, const std::string& path, const std::string& key,
                          bool required) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  if (it == j.end()) {
    if (required) error(path, "missing field \"" + key + "\"");
    return nullptr;
  }
  return &*it;
}

std::optional<std::string> Reader::string(const json& j, const std::string& path,
                                          const std::string& key, bool required) {
  const json* f = field(j, path, key, required);
  if (!f) return std::nullopt;
  if (!f->is_string()) {
    error(child_path(path, key), std::string("expected a string, got ") + type_name(*f));
    return std::nullopt;
  }
  if (f->get<std::string>().empty()) {
    error(child_path(path, key), "must not be empty");
    return std::nullopt;
  }
  return f->get<std::string>();
}

std::optional<double> Reader::number(const json& j, const std::string& path, const std::string& key,
                                     bool required) {
  const json* f = field(j, path, key, required);
  if (!f) return std::nullopt;
  if (!f->is_number()) {
    error(child_path(path, key), std::string("expected a number, got ") + type_name(*f));
    return std::nullopt;
  }
  return f->get<double>();
}

std::optional<bool> Reader::boolean(const json& j, const std::string& path,
                                    const std::string& key) {
  const json* f = field(j, path, key, false);
  if (!f) return std::nullopt;
  if (!f->is_boolean()) {
    error(child_path(path, key), std::string("expected true or false, got ") + type_name(*f));
    return std::nullopt;
  }
  return f->get<bool>();
}

const json* Reader::array(const json& j, const std::string& path, const std::string& key,
                          bool required) {
  const json* f = field(j, path, key, required);
  if (!f) return nullptr;
  if (!f->is_array()) {
    error(child_path(path, key), std::string("expected an array, got ") + type_name(*f));
    return nullptr;
  }
  return f;
}

const json* Reader::object(const json& j, const std::string& path, const std::string& key,
                           bool required) {
  const json* f = field(j, path, key, required);
  if (!f) return nullptr;
  if (!f->is_object()) {
    error(child_path(path, key), std::string("expected an object, got ") + type_name(*f));
    return nullptr;
  }
  return f;
}

std::optional<std::vector<std::string>> Reader::strings(const json& j, const std::string& path,
                                                        const std::string& key, bool required) {
  const json* a = array(j, path, key, required);
  if (!a) return std::nullopt;
  std::vector<std::string> out;
  bool ok = true;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const json& item = (*a)[i];
    if (!item.is_string() || item.get<std::string>().empty()) {
      error(index_path(child_path(path, key), i), "expected a non-empty string");
      ok = false;
      continue;
    }
    out.push_back(item.get<std::string>());
  }
  if (!ok) return std::nullopt;
  return out;
}

bool Reader::header(const json& doc, const std::string& kind) {
  if (!doc.is_object()) {
    error("", "expected a JSON object");
    return false;
  }
  auto k = string(doc, "", "kind");
  if (k && *k != kind) {
    error("kind", "expected \"" + kind + "\", got \"" + *k + "\"");
    return false;
  }
  auto v = number(doc, "", "format_version");
  if (v && *v != 1) error("format_version", "unsupported format version (expected 1)");
  return k.has_value();
}

std::optional<std::string> Reader::id_part(const json& j, const std::string& path,
                                           const std::string& key) {
  auto value = string(j, path, key);
  if (value && value->find(':') != std::string::npos) {
    error(child_path(path, key),
          "'" + *value + "' must not contain ':' (it separates the parts of a trial id)");
    return std::nullopt;
  }
  return value;
}

void Reader::check_id_parts(const std::vector<std::string>& items, const std::string& key) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].find(':') != std::string::npos) {
      error(index_path(key, i),
            "'" + items[i] + "' must not contain ':' (it separates the parts of a trial id)");
    }
  }
}

Result<json> read_json_file(const std::string& path) {
  Result<std::string> text = read_text_file(path);
  if (!text) return fail(text.error().message);
  try {
    return json::parse(*text);
  } catch (const json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number such as 1e999.
    return fail(path + ": not valid JSON: " + e.what());
  }
}

std::string document_kind(const json& doc) {
  if (doc.is_object() && doc.contains("kind") && doc["kind"].is_string()) {
    return doc["kind"].get<std::string>();
  }
  return "";
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string relative_to(const std::string& dir, const std::string& path) {
  std::error_code ec;
  auto rel = fs::relative(path, dir, ec);
  if (ec || rel.empty() || rel.native().rfind("..", 0) == 0) return path;
  return rel.generic_string();
}

}  // namespace lipbench::scenario_detail
