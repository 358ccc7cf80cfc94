#pragma once
/// \file allocation_internal.h
/// \brief Helpers shared by the allocation core's translation units (not installed).

#include "dhrta/allocation_types.h"

#include <vector>

namespace dhrta
{

/// Travel time as used by the core: NaN or negative means unreachable (+inf).
double sanitizeTravel(double t);

/// `goals` in the order the estimates count them: the final goals (Goal::final)
/// after the others, each part in its own order.  Returns `goals` itself when
/// that is already so, else `*scratch` filled with the reordered list.
const std::vector<std::size_t>& finalsLast(const Mission& mission, const std::vector<std::size_t>& goals,
                                           std::vector<std::size_t>* scratch);

/// capable(robot, goal) for every pair, precomputed (goal-major).
class CapabilityMatrix
{
public:
  explicit CapabilityMatrix(const Mission& mission);
  bool can(std::size_t goal, std::size_t robot) const { return bits_[goal * robots_ + robot] != 0; }

private:
  std::size_t robots_;
  std::vector<char> bits_;
};

}  // namespace dhrta
