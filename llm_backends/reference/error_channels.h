#pragma once
// The reference model's error channels: seeded mechanisms that corrupt one kind of model act
// (reading the instruction, remembering the world, writing names or a plan in free text,
// allocating in free text, writing a dependency graph, speaking in a dialogue, scoring
// candidates). A channel never knows which planner asks: a planner meets a channel only through
// the acts its prompts ask for. The one list of channels (error_channels()) is what the backend
// spec, the model profiles (model_profile.h), `lipbench calibrate` and `lipbench sweep` use.
// docs/reference-model.md documents each channel with the failure mode it models.

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "llm_backends/reference/reference_model.h"
#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"

namespace lipbench::llm {

/// The kinds of model act a channel can corrupt.
enum class ModelAct {
  instruction_reading,   ///< understanding the instruction (every planner)
  world_memory,          ///< remembering where objects are from the observation (every planner)
  free_text_names,       ///< writing object names in a free-text answer
  free_text_plan,        ///< writing a list of steps in a free-text answer
  transfer_planning,     ///< planning a transfer between areas, in any answer that plans one
  free_text_allocation,  ///< choosing robots for skills in a free-text answer
  dependency_graph,      ///< writing the dependency edges of a skill list
  dialogue_turn,         ///< speaking in a multi-agent dialogue
  feedback_reading,      ///< re-planning from the environment's feedback on a refused plan
  scoring,               ///< the log-probabilities of candidate continuations
  long_context           ///< every act of a prompt, as the prompt's world description grows
};

/// "instruction reading", "world memory", ... (the act's name in docs and reports).
std::string_view to_string(ModelAct act);

/// How context_load scales a channel's rate in a world of f times the reference world's
/// information (noise_for_world_size).
enum class ContextScaling {
  chances,  ///< a probability p per chance to err acts as 1 - (1 - p)^f
  count,    ///< an expected count of errors per chance grows to rate * f
  none      ///< kept (score_temperature, by choice: docs/reference-model.md; context_load)
};

/// One error channel: its spec key and profile field, the act it corrupts, its range and what it
/// models.
struct ErrorChannelInfo {
  std::string_view name;          ///< spec key, profile field, `sweep --channel` name
  ModelAct act;                   ///< the kind of model act it corrupts
  double maximum;                 ///< rates lie in [0, maximum]; 1 for probabilities
  std::string_view unit;          ///< what the rate is ("probability per name", ...)
  std::string_view failure_mode;  ///< the failure it models, one sentence
  std::string_view reported;      ///< where the failure mode is reported
  double ReferenceNoise::*field;  ///< where its rate lives
  /// How context_load scales the rate (noise_for_world_size).
  ContextScaling context_scaling = ContextScaling::chances;
};

/// Every channel, in a fixed order (the order of profiles, traces and reports).
const std::vector<ErrorChannelInfo>& error_channels();

/// The channel of that name; nullptr when there is none.
const ErrorChannelInfo* find_error_channel(std::string_view name);

/// True when some channel of `noise` has a rate above zero.
bool has_errors(const ReferenceNoise& noise);

/// The noise with the rate of channel `name` set to `rate`; throws std::invalid_argument naming
/// the channel when there is no such channel or the rate is outside [0, maximum].
void set_channel_rate(ReferenceNoise& noise, std::string_view name, double rate);

/// The world size at which a profile's rates act as written: Environment A's world of four blocks
/// (10 spots of the living-room table, 2 arms, 4 blocks; reference::world_entities), the world of
/// most of Experiment 1's trials in A. Smaller worlds scale the rates down.
inline constexpr double kContextReferenceEntities = 16;

/// context_load: the rates as they act in a prompt whose world description lists `entities`
/// things (reference::world_entities). With f = (entities /
/// kContextReferenceEntities)^context_load, each rate is scaled as its channel's context_scaling
/// says (a probability p per chance as 1 - (1 - p)^f, f chances to err where the reference world
/// has one; a count r as r * f), clipped to its maximum; the scoring temperature and context_load
/// are kept. Unchanged when context_load is 0. The seed is kept, so a channel's generators start
/// alike in every world: the first chance a generator decides errs in a larger world wherever it
/// errs in a smaller one; a channel that draws more values after an error (which spot, which name)
/// then meets its later chances with other values.
ReferenceNoise noise_for_world_size(const ReferenceNoise& noise, std::size_t entities);

namespace reference {

/// A generator seeded by the text, a salt and the seed (FNV-1a of the text).
std::mt19937_64 seeded_rng(std::string_view text, std::uint64_t seed, std::uint64_t salt);

/// world memory: each object on a spot is believed, with probability `rate`, to be on another
/// free spot of its area.
void misremember_locations(TextWorld& world, double rate, std::mt19937_64& rng);

/// The number of descriptions in an instruction that the reader must resolve rather than read
/// off: colours named by a thing or a class ("the colour of the sky", "warm"), places named by
/// relation or order ("clockwise", "diagonally opposite", "beside", "where ... is now").
int description_count(std::string_view instruction);

/// instruction reading: with probability 1 - (1 - rate)^k for k descriptions, one placement of
/// the goal is misread (its target exchanged with another placement's, else moved to another
/// spot of its area, else a distinct choice is read as fixed). Unchanged when nothing to misread.
GoalSpec misread_goal(GoalSpec goal, const TextWorld& world, int descriptions, double rate,
                      std::mt19937_64& rng);

/// The goal's containment relations: placements whose target is a bowl.
int containment_count(const GoalSpec& goal);

/// instruction reading: with probability 1 - (1 - rate)^k for k containment relations of the
/// goal, one of them is grounded wrongly: its object goes into another bowl of the world, else
/// onto a free spot of the container's area (beside it). Unchanged when the goal has none.
GoalSpec misread_containment(GoalSpec goal, const TextWorld& world, double rate,
                             std::mt19937_64& rng);

/// The places a goal names by a spot name that other areas of `world` share (a placement on a
/// spot, a distinct choice among spots of an area): for each, the other areas that have a spot
/// of every name it uses. Places whose names no other area has are left out.
struct SharedPlace {
  std::optional<std::size_t> placement;  ///< index into goal.placements, or
  std::optional<std::size_t> choice;     ///< index into goal.choices
  std::vector<std::string> other_areas;  ///< the same-named candidates besides the meant area
};
std::vector<SharedPlace> shared_places(const GoalSpec& goal, const TextWorld& world);

/// instruction reading (the location_noise rate): a place named by a spot name that k areas
/// share is grounded, with probability 1 - (1 - rate)^(k - 1), on the right spot of one of the
/// other k - 1 areas (uniformly), one draw per place. Unchanged in a world where no two areas
/// share a spot name.
GoalSpec misground_shared_places(GoalSpec goal, const TextWorld& world, double rate,
                                 std::mt19937_64& rng);

/// free-text names: each "colour block|bowl" name and each spot name in `text` is written, with
/// probability `hallucinate`, as a hallucinated one ("purple block") or the wrong kind ("red
/// cube"); with probability `copy`, in the instruction's own words when it uses other words for
/// the kind or the place ("cube", "box", "upper", "edge", "centre"), except in the words of
/// `refused_words` (words of names the environment said it does not know: the writer has learnt
/// they are not the names of this world).
std::string corrupt_free_text_names(const std::string& text, const std::string& instruction,
                                    double hallucinate, double copy, std::mt19937_64& rng,
                                    const std::set<std::string>& refused_words = {});

/// free-text plan: each step of a list of n steps slips with probability min(1, rate * n / 8):
/// it is left out (half the slips) or exchanged with the next step. Longer answers slip more.
std::vector<PlanSkill> slip_steps(std::vector<PlanSkill> steps, double rate, std::mt19937_64& rng);

/// One transfer of an object between areas in a skill list (indices into the list): its
/// transport, the step that put the object on a handover spot for it (loading; none when the
/// object was already loadable), and the next step that moves the object after it (unloading;
/// none when the transport ends at the object's place).
struct Transfer {
  std::size_t transport = 0;
  std::optional<std::size_t> loading, unloading;
};

/// The transfers of a skill list, in the order of their transports. A loading step is the last
/// earlier pick_and_place of the transported object onto a handover spot of `world`.
std::vector<Transfer> find_transfers(const TextWorld& world, const std::vector<PlanSkill>& skills);

/// transfer planning, in a plan (a skill list, a free-text plan, a dialogue's plan): each
/// transfer is planned wrongly with probability `rate`: when it has a loading step, half the
/// time the transport is put before it (the carrier leaves before the object is on it);
/// otherwise one of its steps (loading, transport, unloading) is left out. A transfer's draws
/// come from `seed`, its object and its destination only, so it slips alike in every plan that
/// holds it. Unchanged when the list has no transfer. The transfers of the objects in
/// `planned_right` never slip (their draws are not made; the others' are as without them).
std::vector<PlanSkill> slip_transfers(std::vector<PlanSkill> skills, const TextWorld& world,
                                      double rate, std::uint64_t seed,
                                      const std::set<std::string>& planned_right = {});

/// transfer planning: the generator that decides whether the transfer whose transport is
/// `transport` is planned wrongly (its first draw against the rate) and how; seeded by `seed`,
/// the transported object and the destination only, so that one transfer is planned alike in
/// every answer that holds it (a list, a free-text plan, a dialogue's plan, a dependency graph).
std::mt19937_64 transfer_rng(const PlanSkill& transport, std::uint64_t seed);

/// transfer planning, in a dependency graph of `skills`: a transfer that the model plans wrongly
/// (the same draw as slip_transfers with the same `seed`) has the edges that order its steps
/// (loading -> transport, transport -> unloading) left out, so a carrier may leave before its
/// load is on it or an arm reach for an object still travelling. A transfer the model plans
/// right in its list it orders right in its graph: the misunderstanding is one per transfer,
/// not one per answer.
std::vector<std::pair<std::size_t, std::size_t>> drop_transfer_edges(
    std::vector<std::pair<std::size_t, std::size_t>> edges, const std::vector<PlanSkill>& skills,
    const std::vector<Transfer>& transfers, double rate, std::uint64_t seed);

/// dependency graph: each edge is left out with probability `drop`; each ordered pair of
/// distinct skills gets a wrong edge with probability spurious / n (about `spurious` per skill).
/// The result is sorted and without duplicates.
std::vector<std::pair<std::size_t, std::size_t>> corrupt_edges(
    std::vector<std::pair<std::size_t, std::size_t>> edges, std::size_t skills, double drop,
    double spurious, std::mt19937_64& rng);

/// dialogue turn: the speaker's proposal contradicts the round discussed so far: the skills of
/// two robots of the round are exchanged (with one robot acting, it is given to another robot of
/// `order`). When `allowed` is given and rejects the drawn contradiction, another one it accepts
/// is drawn uniformly from all of them (the speaker still reads what it knows is refused); the
/// round is returned unchanged when it accepts none. Unchanged when the round is empty or `order`
/// has one robot.
std::map<std::string, PlanSkill> contradict_round(
    std::map<std::string, PlanSkill> round, const std::vector<std::string>& order,
    std::mt19937_64& rng,
    const std::function<bool(const std::map<std::string, PlanSkill>&)>& allowed = {});

/// free-text allocation: the probability that a skill is given to the wrong robot when the
/// answer chooses among `robots` robots: 1 - (1 - rate)^(robots - 1), each other robot of the
/// scene one more candidate to confuse the right one with (0 with fewer than two robots).
double misallocation_probability(double rate, std::size_t robots);

/// free-text allocation: each robot of `order` that acts in the round has its skill bound to the
/// wrong robot with misallocation_probability(rate, order.size()): the skill is exchanged with
/// that of another robot of `order`, drawn uniformly (given to it, when it is idle in the round).
/// Whether the other robot can do the skill is not asked (the answer lost track of which robot
/// is where and what it may grasp); the environment's check or the execution says. Unchanged
/// with a rate of 0 or fewer than two robots.
std::map<std::string, PlanSkill> misallocate_round(std::map<std::string, PlanSkill> round,
                                                   const std::vector<std::string>& order,
                                                   double rate, std::mt19937_64& rng);

/// dialogue turn: the round the speaker proposes takes a detour: one robot of the round that
/// places an object (pick_and_place) puts it instead on an intermediate place, a free spot of
/// the object's area (in `world`, as the speaker believes it) that is neither the object's spot,
/// a handover spot, nor the target of any step of `plan`; the object must be moved again later,
/// so the round makes no progress for it and the plan takes a step more. Unchanged when no
/// robot of the round places an object or its area has no such spot.
std::map<std::string, PlanSkill> detour_round(std::map<std::string, PlanSkill> round,
                                              const TextWorld& world,
                                              const std::vector<PlanSkill>& plan,
                                              std::mt19937_64& rng);

/// feedback reading: `text` (a prompt's text from its environment feedback on) as the model takes
/// it in when it re-plans: each line of its "[Environment Feedback]" section (from that header
/// line to the next "[...]" header line or the end) is, with probability `rate`, not taken in and
/// left out, one draw from `rng` per line in order; the header and every line outside the section
/// are kept. A refusal is one line of the section (the refused plan's own lines are read by no
/// act). `text` itself when the rate is 0 or it has no such section.
std::string unread_feedback(std::string_view text, double rate, std::mt19937_64& rng);

/// scoring: the log-probability plus temperature times a standard Gumbel draw, so that the
/// arg-max candidate is a sample of softmax(logprob / temperature). Takes one output of `rng`
/// (std::mt19937_64, or the FirstOutputGenerator of its seed).
template <class Generator>
double noisy_logprob(double logprob, double temperature, Generator& rng) {
  if (temperature <= 0) return logprob;
  std::uniform_real_distribution<double> unit(std::nextafter(0.0, 1.0), 1.0);
  return logprob - temperature * std::log(-std::log(unit(rng)));
}

}  // namespace reference
}  // namespace lipbench::llm
