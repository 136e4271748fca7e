#include "scenarios/min_steps_cache.h"

#include <filesystem>
#include <functional>

#include "harness/simulator.h"
#include "scenarios/json_reader.h"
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
nlohmann::json min_steps_document(const ScenarioCatalog& catalog,
                                  const std::vector<TrialValidation>& results) {
  std::map<std::string, const TrialValidation*> by_id;
  for (const auto& r : results) by_id[r.id] = &r;
  json trials = json::array();
  for (const auto& t : catalog.trials()) {
    const MinStepsResult* computed = nullptr;
    if (auto it = by_id.find(t.id); it != by_id.end() && it->second->computed) {
      computed = &*it->second->computed;
    }
    if (!computed && t.min_steps) {
      trials.push_back({{"id", t.id},
                        {"min_steps", t.min_steps->min_steps},
                        {"method", t.min_steps->method},
                        {"fingerprint", t.min_steps->fingerprint},
                        {"plan", t.min_steps->plan_json}});
      continue;
    }
    if (!computed) continue;
    json steps = json::array();
    for (const auto& step : computed->plan.steps) {
      json s = json::object();
      for (const auto& [robot, skill] : step) s[robot] = to_string(skill);
      steps.push_back(s);
    }
    trials.push_back({{"id", t.id},
                      {"min_steps", computed->steps},
                      {"method", computed->method},
                      {"fingerprint", t.fingerprint},
                      {"plan", steps}});
  }
  return {{"kind", "min_steps"},
          {"format_version", 1},
          {"description",
           "Minimal step counts l_i of every trial, computed by `lipbench scenarios validate "
           "--update-min-steps` (exact search over joint actions in sync mode, see "
           "docs/minimal-steps.md); each plan is a reference plan of exactly min_steps rounds "
           "that the simulator executes to success. `fingerprint` hashes everything the value "
           "depends on; a mismatch marks the record stale."},
          {"trials", trials}};
}

}  // namespace lipbench
