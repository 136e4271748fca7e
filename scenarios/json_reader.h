#pragma once
// Reading the scenario documents: JSON files with field paths and collected errors. Internal to
// the scenarios target.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "util/result.h"

namespace lipbench::scenario_detail {

using nlohmann::json;

/// The largest coordinate, reach or link length an environment may give [m]: a room-sized
/// scene is a few metres, and values beyond this are typing errors (1e300) that would only make
/// the minimal-step search run for a long time.
inline constexpr double kMaxCoordinate = 1000.0;

/// The most characters (bytes of UTF-8) an instruction's text may have: the paper's longest
/// instruction has about 220, and the reference model reads with regular expressions whose
/// matching recurses per character, so a text of tens of thousands would overflow its stack.
inline constexpr std::size_t kMaxInstructionCharacters = 2000;

/// `path`.`key`, or `key` at the top level.
std::string child_path(const std::string& path, const std::string& key);
/// `path`[i].
std::string index_path(const std::string& path, std::size_t i);
/// "a string", "an array", ... for error messages.
const char* type_name(const json& j);

/// Reads fields of one file, collecting "file: path: message" errors.
class Reader {
 public:
  Reader(std::string file, std::vector<std::string>& errors)
      : file_(std::move(file)), errors_(errors) {}

  const std::string& file() const { return file_; }
  void error(const std::string& path, const std::string& message);
  std::size_t error_count() const { return errors_.size(); }

  /// Errors for keys of `j` that are not in `allowed`.
  void known_fields(const json& j, const std::string& path, const std::set<std::string>& allowed);
  const json* field(const json& j, const std::string& path, const std::string& key, bool required);
  std::optional<std::string> string(const json& j, const std::string& path, const std::string& key,
                                    bool required = true);
  /// A string that becomes part of a trial id ("exp1:A:G2-07:C3"): non-empty and without the
  /// ':' that separates the parts.
  std::optional<std::string> id_part(const json& j, const std::string& path,
                                     const std::string& key);
  /// An error for every string of `items` (the array `key`) that contains ':'.
  void check_id_parts(const std::vector<std::string>& items, const std::string& key);
  std::optional<double> number(const json& j, const std::string& path, const std::string& key,
                               bool required = true);
  std::optional<bool> boolean(const json& j, const std::string& path, const std::string& key);
  const json* array(const json& j, const std::string& path, const std::string& key,
                    bool required = true);
  const json* object(const json& j, const std::string& path, const std::string& key,
                     bool required = true);
  std::optional<std::vector<std::string>> strings(const json& j, const std::string& path,
                                                  const std::string& key, bool required = true);
  template <int N>
  std::optional<Eigen::Matrix<double, N, 1>> vector(const json& j, const std::string& path,
                                                    const std::string& key) {
    const json* a = array(j, path, key, true);
    if (!a) return std::nullopt;
    if (a->size() != N ||
        !std::all_of(a->begin(), a->end(), [](const json& x) { return x.is_number(); })) {
      error(child_path(path, key), "expected an array of " + std::to_string(N) + " numbers [m]");
      return std::nullopt;
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = (*a)[static_cast<std::size_t>(i)].get<double>();
    if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      error(child_path(path, key), "coordinates must lie within " +
                                       std::to_string(static_cast<int>(kMaxCoordinate)) +
                                       " m of the origin");
      return std::nullopt;
    }
    return v;
  }
  /// Checks "kind" and "format_version" of a document.
  bool header(const json& doc, const std::string& kind);

 private:
  std::string file_;
  std::vector<std::string>& errors_;
};

/// The parsed document in `path`, or why it cannot be read ("PATH: ...").
Result<json> read_json_file(const std::string& path);

/// "kind" of a document, or "".
std::string document_kind(const json& doc);

/// 64-bit FNV-1a of `text`, as 16 hex digits.
std::string fnv1a_hex(const std::string& text);

/// `path` relative to `dir` when it lies inside it, else `path` unchanged.
std::string relative_to(const std::string& dir, const std::string& path);

}  // namespace lipbench::scenario_detail
