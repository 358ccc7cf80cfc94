/// \file allocation_config.cpp
/// \brief Checking an AllocationConfig (see dhrta/allocation_config.h).

#include "dhrta/allocation_config.h"

#include <cmath>
#include <sstream>

namespace dhrta
{

namespace
{

template <typename T>
Status bad(const std::string& what, const std::string& prefix, const char* name, T value, const char* why)
{
  std::ostringstream msg;
  msg << what << prefix << name << " = " << value << " " << why;
  return Status::error(msg.str());
}

}  // namespace

Status checkAllocationConfig(const AllocationConfig& config, const std::string& prefix, const std::string& what)
{
  // Written so that NaN fails every check.
  if (!(config.gamma >= 0.0 && config.gamma <= 1.0))
  {
    return bad(what, prefix, "gamma", config.gamma, "is outside [0, 1] (Eq. 5 weight of makespan vs distance)");
  }
  if (config.k < 0)
  {
    return bad(what, prefix, "k", config.k, "is negative (number of regions; 0 = number of robots)");
  }
  if (config.k > 1000000)
  {
    return bad(what, prefix, "k", config.k, "is above 1000000");
  }
  if (config.kmeans_max_iterations < 1)
  {
    return bad(what, prefix, "kmeans_max_iterations", config.kmeans_max_iterations, "is less than 1");
  }
  if (config.kmeans_restarts < 0 || config.kmeans_restarts > 1000)
  {
    return bad(what, prefix, "kmeans_restarts", config.kmeans_restarts, "is outside [0, 1000] (0 = auto)");
  }
  if (!(config.improve_time_budget_s >= 0.0 && std::isfinite(config.improve_time_budget_s)))
  {
    return bad(what, prefix, "improve_time_budget_s", config.improve_time_budget_s,
               "is not a finite non-negative number of seconds");
  }
  if (config.improve_max_iterations < 0)
  {
    return bad(what, prefix, "improve_max_iterations", config.improve_max_iterations, "is negative");
  }
  return Status::success();
}

}  // namespace dhrta
