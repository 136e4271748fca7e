#include "planners/smart_llm/plan_language.h"
#include "util/strings.h"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <optional>
#include <vector>

namespace lipbench::smart_llm {

namespace {

/// What the plan language treats as blank around a line's parts.
constexpr std::string_view kBlanks = " \t";

/// A short printable excerpt of a line for error messages.
std::string excerpt(std::string_view s) {
  constexpr std::size_t kMax = 60;
  std::string out(1, '\'');
  out.append(s.substr(0, kMax));
  if (s.size() > kMax) out.append("...");
  out.push_back('\'');
  return out;
}

/// The first byte that is a control character or not part of valid UTF-8: its 0-based column
/// and a description; std::nullopt when the line is clean.
std::optional<std::pair<std::size_t, std::string>> bad_byte(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size()) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7F) {
        return std::pair{i, fmt::format("non-printable byte 0x{:02X}", c)};
      }
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned minimum = 0;
    unsigned code = 0;
    if ((c & 0xE0) == 0xC0) {
      length = 2, minimum = 0x80, code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, minimum = 0x800, code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, minimum = 0x10000, code = c & 0x07;
    } else {
      return std::pair{i, fmt::format("invalid UTF-8 byte 0x{:02X}", c)};
    }
    if (i + length > line.size()) return std::pair{i, "truncated UTF-8 sequence"};
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(line[i + k]);
      if ((next & 0xC0) != 0x80) {
        return std::pair{i + k, fmt::format("invalid UTF-8 byte 0x{:02X}", next)};
      }
      code = (code << 6) | (next & 0x3F);
    }
    if (code < minimum || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return std::pair{i, "invalid UTF-8 sequence"};
    }
    // C1 control characters (U+0080..U+009F) are as unprintable as their ASCII cousins.
    if (code < 0xA0) return std::pair{i, fmt::format("non-printable character U+{:04X}", code)};
    i += length;
  }
  return std::nullopt;
}

bool is_identifier(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

bool is_fence(std::string_view line) { return line.substr(0, 3) == "```"; }

enum class GroupKind { parallel, sequence };

std::string_view keyword(GroupKind kind) {
  return kind == GroupKind::parallel ? "parallel:" : "sequence:";
}

/// The parser's position in the grammar.
struct ParserState {
  enum class Where { before, in_plan, after } where = Where::before;
  std::size_t plan_line = 0;
  std::optional<GroupKind> group;
  std::size_t group_line = 0;
  std::size_t group_lines = 0;                      ///< robot lines in the open group
  std::map<std::string, std::size_t> group_robots;  ///< parallel group: robot -> its line
  std::size_t end_line = 0;
};

}  // namespace

Result<Plan> parse_plan_language(std::string_view text, const Environment& env) {
  Plan plan;
  ParserState st;
  std::size_t number = 0;
  std::size_t start = 0;
  auto error = [&](std::size_t line, const std::string& message) {
    return fail(fmt::format("line {}: {}", line, message));
  };
  while (start <= text.size()) {
    auto newline = text.find('\n', start);
    if (newline == std::string_view::npos) newline = text.size();
    std::string_view raw = text.substr(start, newline - start);
    const bool last = newline == text.size();
    start = newline + 1;
    ++number;
    if (last && raw.empty() && number > 1) {  // the text ended with a newline
      --number;
      break;
    }
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    if (raw.size() > kMaxPlanLineLength) {
      return error(number, fmt::format("line is {} bytes long, more than the {} allowed",
                                       raw.size(), kMaxPlanLineLength));
    }
    if (auto bad = bad_byte(raw)) {
      return error(number, fmt::format("{} at column {}", bad->second, bad->first + 1));
    }
    std::string_view line = trim(raw, kBlanks);
    if (st.where != ParserState::Where::in_plan && is_fence(line)) continue;
    if (auto hash = line.find('#'); hash != std::string_view::npos)
      line = trim(line.substr(0, hash), kBlanks);
    if (line.empty()) continue;

    if (st.where == ParserState::Where::before) {
      if (line != "plan:") {
        return error(number, "expected 'plan:' before " + excerpt(line) +
                                 " (the plan starts with a line 'plan:')");
      }
      st.where = ParserState::Where::in_plan;
      st.plan_line = number;
      continue;
    }
    if (st.where == ParserState::Where::after) {
      return error(number,
                   fmt::format("text after the 'end' of line {}: {}", st.end_line, excerpt(line)));
    }

    if (line == "plan:") {
      return error(number,
                   fmt::format("'plan:' inside the plan opened on line {}; plans do not nest",
                               st.plan_line));
    }
    if (line == "end") {
      if (st.group && st.group_lines == 0) {
        return error(number, fmt::format("empty '{}' group opened on line {}; each group needs at "
                                         "least one '<robot>: <skill>' line",
                                         keyword(*st.group), st.group_line));
      }
      st.where = ParserState::Where::after;
      st.end_line = number;
      continue;
    }
    if (line == "parallel:" || line == "sequence:") {
      const GroupKind kind = line == "parallel:" ? GroupKind::parallel : GroupKind::sequence;
      if (st.group && st.group_lines == 0) {
        return error(number,
                     fmt::format("'{}' nested inside the '{}' group opened on line {}; groups "
                                 "cannot nest (plan: > group > robot lines)",
                                 keyword(kind), keyword(*st.group), st.group_line));
      }
      st.group = kind;
      st.group_line = number;
      st.group_lines = 0;
      st.group_robots.clear();
      if (kind == GroupKind::parallel) plan.steps.emplace_back();
      continue;
    }

    const auto colon = line.find(':');
    if (colon == std::string_view::npos) {
      return error(number, "expected '<robot>: <skill>', 'parallel:', 'sequence:' or 'end', got " +
                               excerpt(line));
    }
    const std::string_view head = trim(line.substr(0, colon), kBlanks);
    const std::string_view body = trim(line.substr(colon + 1), kBlanks);
    if (head == "plan" || head == "parallel" || head == "sequence") {
      return error(number, fmt::format("'{}:' must stand on a line of its own", head));
    }
    if (body.empty()) {
      return error(number, fmt::format("unknown block '{}:' (expected 'parallel:', 'sequence:' or "
                                       "'end', or a skill after the robot name)",
                                       head));
    }
    if (!st.group) {
      return error(number,
                   "robot line outside a group; start a group with 'parallel:' or "
                   "'sequence:' first");
    }
    if (!is_identifier(head)) {
      return error(number, "expected '<robot>: <skill>', got " + excerpt(line));
    }
    const std::string robot(head);
    if (!env.find_arm(robot) && !env.find_mobile(robot)) {
      std::string known;
      for (const auto& name : env.robot_names()) known += (known.empty() ? "" : ", ") + name;
      return error(number, fmt::format("unknown robot '{}' (robots: {})", robot, known));
    }
    if (*st.group == GroupKind::parallel) {
      if (auto seen = st.group_robots.find(robot); seen != st.group_robots.end()) {
        return error(number, fmt::format("{} appears twice in the parallel group opened on line {} "
                                         "(first on line {}); a robot does one skill per step",
                                         robot, st.group_line, seen->second));
      }
      st.group_robots.emplace(robot, number);
    }
    auto skill = parse_skill(body);
    if (!skill) return error(number, skill.error().message);
    if (skill->kind == SkillKind::done) {
      return error(number, "done() is not a plan step; the plan ends with 'end'");
    }
    if (auto names = check_skill_names(env, *skill); !names) {
      return error(number, names.error().message);
    }
    ++st.group_lines;
    if (*st.group == GroupKind::sequence) plan.steps.emplace_back();
    if (!skill->is_idle()) plan.steps.back()[robot] = *skill;
  }
  if (st.where == ParserState::Where::before) {
    return error(number, "missing 'plan:'; the text has no plan");
  }
  if (st.where == ParserState::Where::in_plan) {
    return error(number, fmt::format("missing 'end' of the plan opened on line {}", st.plan_line));
  }
  return plan;
}

std::string render_plan_language(const Plan& plan, const Environment& env) {
  std::string out = "plan:\n";
  for (const auto& step : plan.steps) {
    out += "  parallel:\n";
    if (step.empty()) {
      for (const auto& robot : env.robot_names()) out += "    " + robot + ": stay()\n";
      continue;
    }
    for (const auto& [robot, skill] : step) out += "    " + robot + ": " + to_string(skill) + "\n";
  }
  return out + "end\n";
}

}  // namespace lipbench::smart_llm
