#include "llm_backends/reference/formats.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/instruction.h"

namespace lipbench::llm::reference {

std::uint64_t hash_text(std::string_view text, std::uint64_t salt) {
  return hash_more(1469598103934665603ull ^ (salt * 0x9E3779B97F4A7C15ull), text);
}

std::uint64_t hash_more(std::uint64_t hash, std::string_view text) {
  // FNV-1a byte by byte, eight bytes per loop pass (the chain is sequential; the unrolling only
  // sheds the loop's own instructions).
  constexpr std::uint64_t kPrime = 1099511628211ull;
  const auto* byte = reinterpret_cast<const unsigned char*>(text.data());
  std::size_t left = text.size();
  for (; left >= 8; left -= 8, byte += 8) {
    hash = (hash ^ byte[0]) * kPrime;
    hash = (hash ^ byte[1]) * kPrime;
    hash = (hash ^ byte[2]) * kPrime;
    hash = (hash ^ byte[3]) * kPrime;
    hash = (hash ^ byte[4]) * kPrime;
    hash = (hash ^ byte[5]) * kPrime;
    hash = (hash ^ byte[6]) * kPrime;
    hash = (hash ^ byte[7]) * kPrime;
  }
  for (; left > 0; --left, ++byte) hash = (hash ^ *byte) * kPrime;
  return hash;
}

namespace {

/// The length of the longest common prefix of a and b.
std::size_t shared_prefix(std::string_view a, std::string_view b) {
  const std::size_t n = std::min(a.size(), b.size());
  constexpr std::size_t kBlock = 64;
  std::size_t at = 0;
  while (at + kBlock <= n && std::memcmp(a.data() + at, b.data() + at, kBlock) == 0) at += kBlock;
  // Then eight bytes at a time: the first differing byte is the lowest differing one of the
  // little-endian words.
  for (; at + 8 <= n; at += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a.data() + at, 8);
    std::memcpy(&y, b.data() + at, 8);
    if (x != y) {
      if constexpr (std::endian::native == std::endian::little)
        return at + static_cast<std::size_t>(std::countr_zero(x ^ y)) / 8;
      break;
    }
  }
  while (at < n && a[at] == b[at]) ++at;
  return at;
}

}  // namespace

std::uint64_t first_output(std::uint64_t seed) {
  using Engine = std::mt19937_64;
  // Seeding: x[i] = f (x[i-1] xor (x[i-1] >> (w - 2))) + i; the first output is x[0] after the
  // twist, x[m] xor twist(x[0], x[1]), tempered.
  std::uint64_t x0 = seed, x1 = 0, xm = seed;
  for (std::size_t i = 1; i <= Engine::shift_size; ++i) {
    xm = Engine::initialization_multiplier * (xm ^ (xm >> (Engine::word_size - 2))) + i;
    if (i == 1) x1 = xm;
  }
  constexpr std::uint64_t kUpper = ~std::uint64_t{0} << Engine::mask_bits;
  const std::uint64_t y = (x0 & kUpper) | (x1 & ~kUpper);
  std::uint64_t z = xm ^ (y >> 1) ^ ((y & 1) ? Engine::xor_mask : 0);
  z ^= (z >> Engine::tempering_u) & Engine::tempering_d;
  z ^= (z << Engine::tempering_s) & Engine::tempering_b;
  z ^= (z << Engine::tempering_t) & Engine::tempering_c;
  z ^= z >> Engine::tempering_l;
  return z;
}

FirstOutputGenerator::result_type FirstOutputGenerator::operator()() {
  if (used_) throw std::logic_error("FirstOutputGenerator: asked for a second output");
  used_ = true;
  return value_;
}

double first_uniform_draw(std::uint64_t seed) {
  FirstOutputGenerator first(seed);
  return std::uniform_real_distribution<double>(0, 1)(first);
}

std::uint64_t PrefixHashes::hash(std::string_view text, std::uint64_t salt) const {
  if (text.size() < kShortest) return hash_text(text, salt);
  std::vector<std::shared_ptr<const Recent>> same_salt;
  std::shared_ptr<const std::string> same_text;  // the text, held by an entry of another salt
  {
    std::lock_guard lock(mutex_);
    // Newest first: the latest prompt of a dialogue most often shares the longest prefix.
    const std::size_t count = recent_.size();
    const std::size_t newest = count == 0          ? 0
                               : count < capacity_ ? count - 1
                                                   : (oldest_ + count - 1) % count;
    for (std::size_t k = 0; k < count; ++k) {
      const auto& r = recent_[(newest + count - k) % count];
      if (r->salt == salt) {
        same_salt.push_back(r);
      } else if (!same_text && r->text->size() == text.size() &&
                 std::memcmp(r->text->data(), text.data(), text.size()) == 0) {
        same_text = r->text;
      }
    }
  }
  const Recent* longest = nullptr;
  std::size_t longest_shared = 0;
  for (const auto& r : same_salt) {
    // Only a text that also has the next character can share more than the longest so far.
    if (longest_shared == text.size()) break;
    if (r->text->size() <= longest_shared || (*r->text)[longest_shared] != text[longest_shared])
      continue;
    const std::size_t shared = shared_prefix(*r->text, text);
    if (shared > longest_shared) {
      longest = r.get();
      longest_shared = shared;
    }
  }
  if (longest && longest_shared == text.size() && longest->text->size() == text.size()) {
    // Hashed before under this salt: its last state and the rest after it.
    return hash_more(longest->states.back(), text.substr((longest->states.size() - 1) * kStride));
  }
  auto entry = std::make_shared<Recent>();
  entry->salt = salt;
  entry->text = same_text ? same_text : std::make_shared<const std::string>(text);
  entry->states.reserve(text.size() / kStride + 1);
  if (longest) {
    const auto kept = static_cast<std::ptrdiff_t>(longest_shared / kStride + 1);
    entry->states.assign(longest->states.begin(), longest->states.begin() + kept);
  } else {
    entry->states.push_back(hash_text({}, salt));
  }
  std::uint64_t hash = entry->states.back();
  std::size_t at = (entry->states.size() - 1) * kStride;
  for (; at + kStride <= text.size(); at += kStride) {
    hash = hash_more(hash, text.substr(at, kStride));
    entry->states.push_back(hash);
  }
  hash = hash_more(hash, text.substr(at));
  std::lock_guard lock(mutex_);
  if (recent_.size() < capacity_) {
    recent_.push_back(std::move(entry));
  } else if (capacity_ > 0) {
    recent_[oldest_] = std::move(entry);
    oldest_ = (oldest_ + 1) % capacity_;
  }
  return hash;
}

std::string section_after(const std::string& prompt, const std::string& header) {
  auto at = prompt.find("\n" + header + "\n");
  if (at == std::string::npos) return "";
  at += header.size() + 2;
  auto end = prompt.find("\n[", at);
  return prompt.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
}

std::string last_value(const std::string& prompt, const std::string& key) {
  auto at = prompt.rfind("\n" + key);
  if (at == std::string::npos) {
    if (prompt.rfind(key, 0) != 0) return "";
    at = 0;
  } else {
    at += 1;
  }
  at += key.size();
  return prompt.substr(at, prompt.find('\n', at) - at);
}

std::vector<std::string> numbered_after(const std::string& prompt, const std::string& header) {
  std::vector<std::string> items;
  auto at = prompt.rfind("\n" + header + "\n");
  if (at == std::string::npos) return items;
  std::istringstream lines(prompt.substr(at + header.size() + 2));
  std::string line;
  while (std::getline(lines, line)) {
    auto dot = line.find(". ");
    if (dot == std::string::npos || dot == 0 ||
        !std::all_of(line.begin(), line.begin() + static_cast<long>(dot),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      break;
    }
    items.push_back(line.substr(dot + 2));
  }
  return items;
}

std::string world_key(const TextWorld& world) {
  // Fields end with '\x1f', records with '\x1e': neither occurs in an observation's names.
  std::string key;
  auto field = [&](const std::string& text) {
    key += text;
    key += '\x1f';
  };
  auto list = [&](const std::vector<std::string>& items) {
    for (const auto& item : items) field(item);
    key += '\x1e';
  };
  auto number = [&](double v) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    field(std::string(buffer, end));
  };
  for (const auto& a : world.areas) {
    field(a.name);
    field(a.room);
    list(a.spots);
    list(a.handovers);
  }
  key += "\x1eR";
  for (const auto& r : world.robots) {
    field(r.name);
    field(r.arm ? "arm" : "mobile");
    field(r.area);
    list(r.allowed_colours);
    number(r.base_x);
    number(r.base_y);
    number(r.capacity);
    number(r.reach);
  }
  key += "\x1eO";
  for (const auto& o : world.objects) {
    field(o.name);
    field(std::to_string(static_cast<int>(o.location.kind)));
    field(o.location.area);
    field(o.location.name);
    list(o.reachable_by);
    list(o.graspable_by);
  }
  return key;
}

std::optional<TextWorld> ReferenceContext::remembered_world(const std::string& observation) const {
  return *world_of(observation);
}

std::string ReferenceContext::scene_of(const std::string& prompt) const {
  return reference::scene_of(prompt,
                             [&](const std::string& text) { return world_of(text)->has_value(); });
}

std::shared_ptr<const std::optional<TextWorld>> ReferenceContext::world_of(
    const std::string& observation) const {
  return worlds_.shared(observation, [&]() -> std::optional<TextWorld> {
    auto parsed = parse_world_text(observation);
    if (!parsed) return std::nullopt;
    TextWorld world = *parsed;
    if (noise_.location_noise <= 0) return world;
    std::mt19937_64 generator = rng(observation, 0x10CA7104ull);
    misremember_locations(world, noise_.location_noise, generator);
    return world;
  });
}

std::string InstructionWords::normalized(const std::string& instruction) const {
  return normalized_.get(instruction, [&] { return normalize_instruction(instruction, lexicon_); });
}

TextWorld reading_world(const TextWorld& world) {
  TextWorld read;
  read.areas.reserve(world.areas.size());
  for (const auto& a : world.areas) read.areas.push_back({a.name, a.room, a.spots, a.handovers});
  read.robots.reserve(world.robots.size());
  for (const auto& r : world.robots) {
    // Where the robots stand and what kind they are (places said by a robot: "the corner nearest
    // robot2", "the robots' side"); not what each may grasp or carry.
    TextRobot robot;
    robot.name = r.name;
    robot.arm = r.arm;
    robot.area = r.area;
    robot.base_x = r.base_x;
    robot.base_y = r.base_y;
    robot.reach = r.reach;
    read.robots.push_back(std::move(robot));
  }
  read.objects.reserve(world.objects.size());
  for (const auto& o : world.objects) read.objects.push_back({o.name, o.location, {}, {}});
  return read;
}

Result<GoalSpec> ReferenceContext::goal_for(const TextWorld& full_world,
                                            const std::string& instruction, TaskText kind) const {
  const std::string text = normalized(instruction);
  // The reading sees only its part of the world, so worlds that differ elsewhere (another
  // robot's view, other constraints, reachability) share one reading.
  const TextWorld world = reading_world(full_world);
  // The misreading channels (and location_noise's grounding of shared spot names) draw from
  // the instruction's own words: with them, two instructions of one normalised text may be read
  // differently. A statement is not read through them: its key is the noiseless model's. A
  // second reading draws with salts of its own.
  const bool misreads =
      kind != TaskText::statement &&
      (noise_.misread > 0 || noise_.containment_misread > 0 || noise_.location_noise > 0);
  const std::uint64_t again = misreads && kind == TaskText::second_reading ? 0x2EADA6A1ull : 0;
  const std::string key = (again ? "\x1f" : "") + (misreads ? instruction + '\x1d' + text : text) +
                          '\x1d' + world_key(world);
  return goals_.get(key, [&]() -> Result<GoalSpec> {
    auto goal = parse_normalized_instruction(text, world);
    if (!goal) return goal;
    // One reading per instruction (and seed): every prompt of a trial misreads it alike.
    GoalSpec read = std::move(*goal);
    if (!misreads) return read;
    if (noise_.misread > 0) {
      std::mt19937_64 generator = rng(instruction, 0x3E5DEADull ^ again);
      read = misread_goal(std::move(read), world, description_count(instruction), noise_.misread,
                          generator);
    }
    if (noise_.containment_misread > 0) {
      std::mt19937_64 generator = rng(instruction, 0xC0274141ull ^ again);
      read = misread_containment(std::move(read), world, noise_.containment_misread, generator);
    }
    if (noise_.location_noise > 0) {
      std::mt19937_64 generator = rng(instruction, 0x5A3EA4EAull ^ again);
      read = misground_shared_places(std::move(read), world, noise_.location_noise, generator);
    }
    return read;
  });
}

std::string ReferenceContext::no_plan_reason(const TextWorld& world,
                                             const std::string& instruction) const {
  auto goal = goal_for(world, instruction);
  if (!goal) return goal.error().message;
  if (!plan_for(world, instruction)) return "I find no plan for '" + instruction + "'";
  return "";
}

std::optional<std::vector<PlanSkill>> ReferenceContext::plan_for(
    const TextWorld& world, const std::string& instruction, TaskText kind,
    const RightTransfers& right) const {
  std::string key = std::string(kind == TaskText::statement        ? "\x1e"
                                : kind == TaskText::second_reading ? "\x1f"
                                                                   : "") +
                    instruction + '\x1d';
  if (!right.none() && noise_.transfer_slip > 0) {
    key += right.all ? "*" : "";
    for (const auto& object : right.objects) key += object + '\x1f';
    key += '\x1d';
  }
  key += world_key(world);
  return plans_.get(key, [&]() -> std::optional<std::vector<PlanSkill>> {
    auto goal = goal_for(world, instruction, kind);
    if (!goal) return std::nullopt;
    auto plan = derive_skill_list(world, resolve_goal(world, *goal));
    if (!plan) return plan;
    return as_planned(std::move(*plan), world, instruction, right);
  });
}

std::vector<PlanSkill> ReferenceContext::as_planned(std::vector<PlanSkill> skills,
                                                    const TextWorld& world,
                                                    const std::string& instruction,
                                                    const RightTransfers& right) const {
  if (noise_.transfer_slip <= 0 || right.all) return skills;
  return slip_transfers(std::move(skills), world, noise_.transfer_slip, transfer_seed(instruction),
                        right.objects);
}

std::uint64_t ReferenceContext::transfer_seed(const std::string& instruction) const {
  return hash_text(instruction, noise_.seed ^ 0x7A45F3Eull);
}

std::string ReferenceContext::corrupt_names(const std::string& text, const std::string& instruction,
                                            std::uint64_t salt,
                                            const std::set<std::string>& refused_words) const {
  if (noise_.name_noise <= 0 && noise_.name_copy <= 0) return text;
  std::mt19937_64 generator = rng(text, salt ^ 0x4A3Eull);
  return corrupt_free_text_names(text, instruction, noise_.name_noise, noise_.name_copy, generator,
                                 refused_words);
}

std::mt19937_64 ReferenceContext::rng(std::string_view text, std::uint64_t salt) const {
  // As seeded_rng(text, noise_.seed, salt).
  return std::mt19937_64(text_hashes_.hash(text, noise_.seed ^ salt));
}

std::uint64_t ReferenceContext::rng_prefix(std::string_view prefix, std::uint64_t salt) const {
  // As seeded_rng hashes its text.
  return text_hashes_.hash(prefix, noise_.seed ^ salt);
}

FirstOutputGenerator ReferenceContext::one_draw_after(std::uint64_t prefix,
                                                      std::string_view text) const {
  return FirstOutputGenerator(hash_more(prefix, text));
}

double ReferenceContext::draw(std::string_view text, std::uint64_t salt) const {
  return first_uniform_draw(text_hashes_.hash(text, noise_.seed ^ salt));
}

}  // namespace lipbench::llm::reference
