#pragma once
// Parameter-group schedules for the MH driver (thesis sec. 7.3.5): "we do not optimize
// over all parameters simultaneously ... we optimize over groups of parameters". A
// schedule is data: the groups (named index sets) and a list of (group, iterations)
// steps. In a step only the moves allowed for its group run, and they receive the group
// so that they change nothing outside it.

#include <articulate/core/coordinates.hpp>
#include <articulate/stochastic/proposal.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

struct mh_schedule_step {
  std::string group;           ///< a name in mh_schedule::groups; "" = all parameters
  std::size_t iterations = 0;  ///< MH iterations of this step: default 0, must be set >= 1
};

struct mh_schedule {
  std::vector<parameter_group> groups;
  std::vector<mh_schedule_step> steps;

  [[nodiscard]] std::size_t total_iterations() const noexcept {
    std::size_t total = 0;
    for (const auto& s : steps) total += s.iterations;
    return total;
  }
  /// The group named `name`, or nullptr (also for "").
  [[nodiscard]] const parameter_group* find_group(const std::string& name) const noexcept {
    const auto it = std::find_if(groups.begin(), groups.end(),
                                 [&](const parameter_group& g) { return g.name == name; });
    return it == groups.end() ? nullptr : &*it;
  }
};

/// One step of `iterations` over all parameters (plain Metropolis-Hastings).
[[nodiscard]] inline mh_schedule single_step_schedule(std::size_t iterations) {
  return mh_schedule{{}, {mh_schedule_step{"", iterations}}};
}

/// The range tracker's plan of sec. 7.3.5, 4200 iterations in all:
///   600 head/torso (before candidate generation, Fig. 7.3), then
///   600 head/torso, 600 both arms, 200 right arm, 200 left arm,
///   and twice (600 head/torso, 200 left arm, 200 right arm).
/// The three groups come from the body model; "both_arms" is their arm union.
/// (The per-group counts of the last two rounds are not printed in the thesis; these are
/// the ones that make its stated totals, 3600 + 600 = 4200.)
[[nodiscard]] inline mh_schedule range_tracker_schedule(parameter_group head_torso,
                                                        parameter_group left_arm,
                                                        parameter_group right_arm) {
  parameter_group both{"both_arms", left_arm.parameters};
  both.parameters.insert(both.parameters.end(), right_arm.parameters.begin(),
                         right_arm.parameters.end());
  const std::string h = head_torso.name, l = left_arm.name, r = right_arm.name;
  mh_schedule s;
  s.groups = {std::move(head_torso), std::move(left_arm), std::move(right_arm), std::move(both)};
  s.steps = {{h, 600}, {h, 600}, {"both_arms", 600}, {r, 200}, {l, 200}, {h, 600},
             {l, 200}, {r, 200}, {h, 600},           {l, 200}, {r, 200}};
  return s;
}

}  // namespace articulate
