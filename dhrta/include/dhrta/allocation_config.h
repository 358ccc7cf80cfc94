#pragma once
/// \file allocation_config.h
/// \brief The one check of an AllocationConfig (gamma of Eq. 5 of Carreno et
/// al., ICAPS 2020, k of Robot Distribution, seed, improvement phase), used by
/// validate(), the mission files and the ROS parameters alike.  Plain C++, no ROS.

#include <string>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// Check a configuration: gamma in [0, 1], k in [0, 1e6] (0 = number of robots),
/// kmeans_max_iterations >= 1, kmeans_restarts in [0, 1000],
/// improve_time_budget_s >= 0 and finite, improve_max_iterations >= 0.
/// \param[in] config the values to check
/// \param[in] prefix prepended to every parameter name in the message (e.g. "/dhrta/allocation/")
/// \param[in] what the message's first words (e.g. "parameter ", "config: ")
/// \return an error naming the parameter and its value, e.g.
///         "parameter /dhrta/allocation/gamma = 1.5 is outside [0, 1]"
Status checkAllocationConfig(const AllocationConfig& config, const std::string& prefix = "",
                             const std::string& what = "parameter ");

}  // namespace dhrta
