#pragma once
// Test support for the report's pictures and pages: parsing a document as XML with Python's
// xml.etree (tests/report/xml_summary.py) and counting its elements by class, running a command
// and capturing its output, and trial records to draw.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace lipbench::report::testing {

/// An element of a parsed document that has a class attribute.
struct Element {
  std::string tag;
  std::vector<std::string> classes;
  nlohmann::json data;  ///< its data-* attributes
  bool has(const std::string& c) const {
    return std::find(classes.begin(), classes.end(), c) != classes.end();
  }
};

/// What parsing a document gave.
struct XmlSummary {
  bool ok = false;
  std::string error;
  std::string root;
  std::vector<Element> elements;

  /// Elements of this tag having every class of `classes` (space-separated).
  std::vector<Element> find(const std::string& tag, const std::string& classes) const {
    std::vector<Element> out;
    std::istringstream words(classes);
    std::vector<std::string> wanted{std::istream_iterator<std::string>(words), {}};
    for (const auto& e : elements) {
      if (e.tag != tag) continue;
      if (std::all_of(wanted.begin(), wanted.end(), [&](const auto& c) { return e.has(c); })) {
        out.push_back(e);
      }
    }
    return out;
  }
};

/// Exit status and standard output of a shell command.
struct CommandOutput {
  int status = -1;  ///< -1 when it did not exit normally
  std::string out;
};

/// Runs `command` with /bin/sh and captures its standard output (redirect stderr in the command).
inline CommandOutput run_command(const std::string& command) {
  CommandOutput result;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// A fresh directory for the current test under the system's temporary directory.
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lipbench-report-" + std::string(info->test_suite_name()) + "-" + info->name() +
                    "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Parses the file with tests/report/xml_summary.py.
inline XmlSummary parse_xml_file(const std::filesystem::path& path) {
  const std::string script = std::string(LIPBENCH_SOURCE_DIR) + "/tests/report/xml_summary.py";
  const CommandOutput run = run_command("python3 '" + script + "' '" + path.string() + "'");
  XmlSummary summary;
  if (run.status != 0) {
    summary.error = "python3 " + script + " failed with status " + std::to_string(run.status);
    return summary;
  }
  const nlohmann::json j = nlohmann::json::parse(run.out);
  summary.ok = j.at("ok").get<bool>();
  summary.error = j.value("error", "");
  summary.root = j.value("root", "");
  for (const auto& e : j.value("elements", nlohmann::json::array())) {
    Element element;
    element.tag = e[0].get<std::string>();
    std::istringstream words(e[1].get<std::string>());
    for (std::string w; words >> w;) element.classes.push_back(w);
    element.data = e[2];
    summary.elements.push_back(std::move(element));
  }
  return summary;
}

/// Writes `document` to a file of the current test and parses it.
inline XmlSummary parse_xml(const std::string& document, const std::string& name = "doc.xml") {
  const auto path = test_dir() / name;
  write_file(path, document);
  return parse_xml_file(path);
}

/// A timeline entry as trial records hold it.
inline nlohmann::json entry(const std::string& robot, const std::string& skill, int step,
                            double start, double end, const std::string& reason = "") {
  return {{"robot", robot},
          {"skill", skill},
          {"step", step},
          {"start_s", start},
          {"end_s", end},
          {"succeeded", reason.empty()},
          {"reason", reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(reason)}};
}

/// A trial record of `planner` with the given timeline and trace (the metric fields filled in).
inline nlohmann::json record(const std::string& trial, const std::string& planner,
                             nlohmann::json timeline, nlohmann::json trace, bool success,
                             const std::string& failure_kind = "",
                             const std::string& failure = "") {
  return {{"trial", trial},
          {"planner", planner},
          {"success", success},
          {"failure", success ? nlohmann::json(nullptr) : nlohmann::json(failure)},
          {"failure_kind", success ? nlohmann::json(nullptr) : nlohmann::json(failure_kind)},
          {"steps", 2},
          {"min_steps", 2},
          {"spl", success ? 1.0 : 0.0},
          {"process_time_s", 12.5},
          {"planner_time_s", 0.5},
          {"llm_time_s", 12.0},
          {"llm_time_source", "modelled"},
          {"llm_calls", 7},
          {"llm_generate_calls", 1},
          {"llm_score_calls", 6},
          {"llm_failed_calls", 0},
          {"tokens_in", 3400},
          {"tokens_out", 120},
          {"cache_hits", 3},
          {"makespan_s", 15.0},
          {"mode", "sync"},
          {"timeline", std::move(timeline)},
          {"final_state",
           {{"objects",
             {{"red block", "on living room table, middle"},
              {"blue block", "on living room table, top right corner"},
              {"green block", "on living room table, top left corner"},
              {"yellow block", "on red block"}}},
            {"mobile_robots", nlohmann::json::object()}}},
          {"trace", std::move(trace)}};
}

/// A LiP-LLM record: skill list (with a stay()), a rejected cyclic graph then an accepted one
/// with one edge 1 -> 2, two allocation steps, and node 2 failing in step 2 while robot2 stays.
inline nlohmann::json lip_llm_record() {
  using nlohmann::json;
  json trace = json::array();
  trace.push_back(
      {{"event", "skill_list"},
       {"skills",
        {"pick_and_place(red block, middle)", "stay()", "pick_and_place(blue block, red block)",
         "pick_and_place(green block, top left corner)"}}});
  trace.push_back(
      {{"event", "dependencies"}, {"attempt", 0}, {"edges", {{1, 2}, {2, 1}}}, {"cycle", true}});
  trace.push_back(
      {{"event", "dependencies"}, {"attempt", 1}, {"edges", {{1, 2}}}, {"cycle", false}});
  trace.push_back(
      {{"event", "allocation"},
       {"step", 1},
       {"assignment",
        {{"robot1", {{"node", 1}, {"skill", "pick_and_place(red block, middle)"}}},
         {"robot2", {{"node", 3}, {"skill", "pick_and_place(green block, top left corner)"}}}}}});
  trace.push_back(
      {{"event", "allocation"},
       {"step", 2},
       {"assignment",
        {{"robot1", {{"node", 2}, {"skill", "pick_and_place(blue block, red block)"}}}}}});
  json timeline = {entry("robot1", "pick_and_place(red block, middle)", 1, 0, 8),
                   entry("robot2", "pick_and_place(green block, top left corner)", 1, 0, 10),
                   entry("robot2", "stay()", 2, 10, 10),
                   entry("robot1", "pick_and_place(blue block, red block)", 2, 10, 15,
                         "blue block is out of reach & <not> graspable")};
  return record("exp1:A:G1-01:C1", "lip-llm", timeline, trace, false, "skill",
                "robot1 pick_and_place(blue block, red block): blue block is out of reach");
}

/// A RoCo record (no graph in its trace): five skills of two robots over three steps.
inline nlohmann::json roco_record() {
  nlohmann::json timeline = {
      entry("robot1", "pick_and_place(red block, middle)", 1, 0, 8),
      entry("robot2", "pick_and_place(green block, top left corner)", 1, 0, 9),
      entry("robot2", "pick_and_place(blue block, top right corner)", 2, 9, 15),
      entry("robot1", "pick_and_place(yellow block, red block)", 2, 9, 17),
      entry("robot2", "pick_and_place(green block, yellow block)", 3, 17, 25),
      entry("robot1", "stay()", 3, 17, 17)};
  nlohmann::json trace = {{{"event", "dialogue"}, {"step", 1}, {"outcome", "execute"}}};
  return record("exp1:A:G1-01:C1", "roco", timeline, trace, true);
}

}  // namespace lipbench::report::testing
