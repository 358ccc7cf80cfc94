#pragma once
/// \file allocation_config.h
/// \brief Checking an AllocationConfig read from parameters (gamma of Eq. 5 of
/// Carreno et al., ICAPS 2020, k of Robot Distribution, seed, improvement
/// phase).  Plain C++, no ROS, so the check is unit-tested without a master.

#include <string>

#include "dhrta/allocation.h"

namespace dhrta
{

/// Check a configuration: gamma in [0, 1], k >= 0 (0 = number of robots),
/// kmeans_max_iterations >= 1, improve_time_budget_s >= 0 and finite,
/// improve_max_iterations >= 0.
/// \param[in] config the values to check
/// \param[in] prefix prepended to every parameter name in the message (e.g. "/dhrta/allocation/")
/// \return an error naming the parameter and its value, e.g.
///         "parameter /dhrta/allocation/gamma = 1.5 is outside [0, 1]"
Status checkAllocationConfig(const AllocationConfig& config, const std::string& prefix = "");

}  // namespace dhrta
