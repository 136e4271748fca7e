#include "scenarios/min_steps_cache.h"

#include <filesystem>
#include <functional>
#include <set>

#include "harness/simulator.h"
#include "scenarios/json_reader.h"
#include "util/strings.h"
#include "util/text_file.h"

namespace lipbench {

namespace scenario_detail {

namespace {

/// Bumped whenever the search's model or the simulator's rules change what l_i is.
constexpr const char* kMinStepsModel = "min-steps model 2 (arm routes at travel heights)";

/// Builds the document of a min_steps.json from nlohmann's SAX events (as json::parse does),
/// leaving out every record of "trials" whose "id" `wanted` does not take: once a record's id
/// is read, the rest of an unwanted record is only tokenised, not built, and the record is a
/// discarded value (so that the others keep their index). A record whose id comes after other
/// fields is built up to it; one without an id is kept whole.
class MinStepsDocumentBuilder {
 public:
  explicit MinStepsDocumentBuilder(const std::function<bool(std::string_view)>& wanted)
      : wanted_(wanted) {}

  json& document() { return root_; }
  const std::string& error() const { return error_; }

  bool null() { return value(nullptr); }
  bool boolean(bool v) { return value(v); }
  bool number_integer(json::number_integer_t v) { return value(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value(v); }
  bool number_float(json::number_float_t v, const json::string_t&) { return value(v); }
  bool binary(json::binary_t& v) { return value(std::move(v)); }
  bool string(json::string_t& v) {
    if (skipped_ > 0) return true;
    if (id_next_ && stack_.size() == 3) {
      id_next_ = false;
      if (!wanted_(std::string_view(v).substr(0, v.find(':')))) {
        trials_->back() = json(json::value_t::discarded);  // keeps the others' indexes
        stack_.pop_back();
        skipped_ = 1;
        return true;
      }
    }
    return value(std::move(v));
  }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    if (skipped_ > 0) return true;
    id_next_ = stack_.size() == 3 && stack_[1] == trials_ && k == "id";
    if (stack_.size() == 1) trials_next_ = k == "trials";
    member_ = &(*stack_.back())[k];
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    error_ = e.what();
    return false;
  }

 private:
  /// Where the next value goes: the root, the end of an array or the member of the last key.
  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    if (stack_.back()->is_array()) {
      stack_.back()->push_back(std::move(v));
      return &stack_.back()->back();
    }
    *member_ = std::move(v);
    return member_;
  }
  bool value(json&& v) {
    if (skipped_ == 0) {
      id_next_ = false;
      place(std::move(v));
    }
    return true;
  }
  bool open(json&& container) {
    if (skipped_ > 0) {
      ++skipped_;
      return true;
    }
    const bool trials = stack_.size() == 1 && trials_next_ && container.is_array();
    id_next_ = false;
    stack_.push_back(place(std::move(container)));
    if (trials) trials_ = stack_.back();
    return true;
  }
  bool close() {
    if (skipped_ > 0) {
      --skipped_;
      return true;
    }
    stack_.pop_back();
    return true;
  }

  const std::function<bool(std::string_view)>& wanted_;
  json root_;
  std::vector<json*> stack_;  ///< the open containers, outermost first
  json* member_ = nullptr;    ///< the member the last key names
  json* trials_ = nullptr;    ///< the root's "trials" array, once open
  bool trials_next_ = false;  ///< the last key of the root is "trials"
  bool id_next_ = false;      ///< the next value is the "id" of a record of "trials"
  int skipped_ = 0;           ///< containers open inside the record being left out
  std::string error_;
};

/// The document of `file` without the records `wanted` does not take (every record when it is
/// empty); errors as read_json_file's.
Result<json> read_min_steps_document(const std::string& file,
                                     const std::function<bool(std::string_view)>& wanted) {
  if (!wanted) return read_json_file(file);
  Result<std::string> text = read_text_file(file);
  if (!text) return fail(text.error().message);
  MinStepsDocumentBuilder builder(wanted);
  if (!json::sax_parse(*text, &builder)) return fail(file + ": not valid JSON: " + builder.error());
  return std::move(builder.document());
}

}  // namespace

MinStepsCache read_min_steps_cache(const std::string& file, std::vector<std::string>& errors,
                                   const std::function<bool(std::string_view)>& wanted) {
  MinStepsCache cache;
  cache.file = file;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return cache;
  auto doc = read_min_steps_document(file, wanted);
  Reader r(file, errors);
  if (!doc) {
    errors.push_back(doc.error().message);
  } else if (r.header(*doc, "min_steps")) {
    if (const json* list = r.array(*doc, "", "trials")) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const json& t = (*list)[i];
        if (t.is_discarded()) continue;  // a record `wanted` left out
        const std::string p = index_path("trials", i);
        auto id = r.string(t, p, "id");
        if (id && wanted && !wanted(std::string_view(*id).substr(0, id->find(':')))) continue;
        auto steps = r.number(t, p, "min_steps");
        auto method = r.string(t, p, "method");
        auto fingerprint = r.string(t, p, "fingerprint");
        const json* plan = r.array(t, p, "plan");
        if (!id || !steps || !method || !fingerprint || !plan) continue;
        MinStepsRecord rec;
        rec.min_steps = static_cast<int>(*steps);
        rec.method = *method;
        rec.fingerprint = *fingerprint;
        rec.plan_json = *plan;
        cache.records[*id] = rec;
      }
    }
  }
  return cache;
}

std::string fingerprint_environment(const EnvironmentData& data) {
  json environment = data.json;
  environment.erase("constraints");
  return environment.dump();
}

std::string min_steps_fingerprint(const FingerprintDocuments& documents, const std::string& level,
                                  const RobotConstraint& constraint) {
  const json grasp = constraint.json.value("grasp", json::object());
  return fnv1a_hex(std::string(kMinStepsModel) + "\n" + documents.environment + "\n" +
                   documents.instruction + "\n" + level + "\n" + constraint.name + "\n" +
                   grasp.dump());
}

void attach_cached_min_steps(Trial& t, MinStepsCache& cache, std::vector<std::string>& errors) {
  auto it = cache.records.find(t.id);
  if (it == cache.records.end() || it->second.fingerprint != t.fingerprint) return;
  auto plan =
      plan_from_json(json{{"steps", it->second.plan_json}}, cache.file + ": " + t.id, t.env);
  if (plan) {
    it->second.plan = *plan;
    t.min_steps = it->second;
  } else {
    errors.push_back(plan.error().message);
  }
}

}  // namespace scenario_detail

using scenario_detail::json;

std::vector<std::string> check_cached_min_steps(const Trial& trial) {
  std::vector<std::string> errors;
  if (!trial.min_steps) return errors;
  const MinStepsRecord& rec = *trial.min_steps;
  ExecutionResult run = execute_plan(trial.env, trial.initial, rec.plan, ExecutionMode::sync);
  const GoalCheck goal = evaluate(trial.goal, trial.env, run.final_state);
  if (!run.success) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan fails in the simulator: " +
                     run.failure->robot + " " + run.failure->skill + ": " + run.failure->reason);
  } else if (!goal.satisfied) {
    errors.push_back("min_steps.json: " + trial.id +
                     ": cached plan does not reach the goal: " + goal.unsatisfied.front());
  } else if (run.steps != rec.min_steps) {
    errors.push_back("min_steps.json: " + trial.id + ": cached plan has " +
                     std::to_string(run.steps) + " steps, min_steps says " +
                     std::to_string(rec.min_steps));
  }
  return errors;
}
namespace {

/// The description a min_steps.json written from scratch carries.
constexpr const char* kMinStepsDescription =
    "Minimal step counts l_i of every trial, computed by `lipbench scenarios validate "
    "--update-min-steps` (exact search over joint actions in sync mode, see "
    "docs/minimal-steps.md); each plan is a reference plan of exactly min_steps rounds that the "
    "simulator executes to success. `fingerprint` hashes everything the value depends on; a "
    "mismatch marks the record stale.";

/// One record of "trials", one line of the file.
struct RecordLine {
  std::string id;
  std::string text;  ///< the line without its comma and newline
};

/// A min_steps.json cut at its records: the lines up to and with `"trials": [`, the records
/// one per line, and the lines from the closing `]` on, each part byte for byte.
struct MinStepsLines {
  std::string head;
  std::vector<RecordLine> records;
  std::string tail;
};

/// `text` cut into MinStepsLines; an empty text is a file with no records. Errors name `file`
/// and the line that does not fit.
Result<MinStepsLines> split_min_steps_text(const std::string& file, const std::string& text) {
  MinStepsLines out;
  if (text.empty()) {
    json header = {
        {"kind", "min_steps"}, {"format_version", 1}, {"description", kMinStepsDescription}};
    std::string head = header.dump(2);
    head.erase(head.find_last_of('}'));
    out.head = std::string(trim_right(head)) + ",\n  \"trials\": [\n";
    out.tail = "  ]\n}\n";
    return out;
  }
  const auto wrong = [&](std::size_t line, const std::string& why) {
    return fail(file + ":" + std::to_string(line) + ": " + why +
                " (min_steps.json holds one record of \"trials\" per line, as `lipbench "
                "scenarios validate --update-min-steps` writes it)");
  };
  enum class Part { head, records, tail } part = Part::head;
  std::set<std::string> ids;
  std::size_t line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t newline = text.find('\n', pos);
    const std::size_t next = newline == std::string::npos ? text.size() : newline + 1;
    const std::string_view whole(text.data() + pos, next - pos);
    const std::string_view content = trim(whole);
    ++line;
    pos = next;
    if (part == Part::head) {
      out.head += whole;
      if (content == "\"trials\": [") part = Part::records;
      continue;
    }
    if (part == Part::tail) {
      out.tail += whole;
      continue;
    }
    if (content.starts_with("]")) {
      if (!out.records.empty() && out.records.back().text.back() == ',') {
        return wrong(line - 1, "a comma after the last record");
      }
      out.tail += whole;
      part = Part::tail;
      continue;
    }
    if (!out.records.empty() && out.records.back().text.back() != ',') {
      return wrong(line - 1, "no comma after the record");
    }
    if (!out.records.empty()) out.records.back().text.pop_back();
    const std::string_view record_text = trim_right(trim_right(whole), ",");
    const json record = json::parse(trim(record_text), nullptr, false);
    if (!record.is_object() || !record.contains("id") || !record["id"].is_string()) {
      return wrong(line, "not one whole record with an \"id\"");
    }
    const std::string id = record["id"].get<std::string>();
    if (!ids.insert(id).second) return wrong(line, "a second record of " + id);
    // The line's own comma stays on it until the next record shows it is not the last.
    out.records.push_back({id, std::string(trim_right(whole))});
  }
  if (part == Part::head) return wrong(1, "no line `\"trials\": [`");
  if (part == Part::records) return wrong(line, "no line `]` closing \"trials\"");
  return out;
}

/// The line of a record computed now.
std::string record_line(const Trial& trial, const MinStepsResult& computed) {
  json steps = json::array();
  for (const auto& step : computed.plan.steps) {
    json s = json::object();
    for (const auto& [robot, skill] : step) s[robot] = to_string(skill);
    steps.push_back(s);
  }
  const json record = {{"id", trial.id},
                       {"min_steps", computed.steps},
                       {"method", computed.method},
                       {"fingerprint", trial.fingerprint},
                       {"plan", steps}};
  return "    " + record.dump();
}

}  // namespace

Result<MinStepsUpdate> update_min_steps_text(const ScenarioCatalog& catalog,
                                             const std::vector<TrialValidation>& results,
                                             const std::string& file, const std::string& text,
                                             bool remove_unknown) {
  auto split = split_min_steps_text(file, text);
  if (!split) return fail(split.error().message);
  MinStepsLines& lines = *split;
  std::map<std::string, std::size_t> line_of;  ///< index in lines.records, by id
  for (std::size_t i = 0; i < lines.records.size(); ++i) line_of[lines.records[i].id] = i;
  std::map<std::string, const MinStepsResult*> computed;
  for (const auto& r : results) {
    if (r.computed) computed[r.id] = &*r.computed;
  }

  MinStepsUpdate update;
  // New lines after the existing line of that index; index 0 is the front, i + 1 line i.
  std::vector<std::vector<std::string>> inserted(lines.records.size() + 1);
  std::size_t anchor = 0;
  for (const Trial& t : catalog.trials()) {
    const auto line = line_of.find(t.id);
    const auto result = computed.find(t.id);
    if (line != line_of.end()) anchor = line->second + 1;
    if (result == computed.end()) continue;
    if (line == line_of.end()) {
      inserted[anchor].push_back(record_line(t, *result->second));
      ++update.added;
      continue;
    }
    const bool current = t.min_steps && t.min_steps->min_steps == result->second->steps &&
                         check_cached_min_steps(t).empty();
    if (!current) {
      lines.records[line->second].text = record_line(t, *result->second);
      ++update.changed;
    }
  }

  std::vector<std::string> out = inserted[0];
  for (std::size_t i = 0; i < lines.records.size(); ++i) {
    if (remove_unknown && !catalog.find(lines.records[i].id)) {
      ++update.removed;
    } else {
      out.push_back(std::move(lines.records[i].text));
    }
    out.insert(out.end(), inserted[i + 1].begin(), inserted[i + 1].end());
  }
  update.kept = static_cast<int>(lines.records.size()) - update.changed - update.removed;
  update.text = lines.head + join(out, ",\n") + (out.empty() ? "" : "\n") + lines.tail;
  return update;
}

}  // namespace lipbench
