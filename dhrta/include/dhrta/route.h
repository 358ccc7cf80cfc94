#pragma once
/// \file route.h
/// \brief The makespan estimate of one robot's route (travel + execution, Carreno et
/// al., ICAPS 2020, Eq. 4).  Implemented in src/core/allocation.cpp.

#include <cstddef>
#include <vector>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// Estimated makespan of one robot doing `goals` in order from its start:
/// sum of travel times plus execution times (no return).  Sets *travel_out
/// (when not null) to the travel part.
double routeMakespan(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                     const std::vector<std::size_t>& goals, double* travel_out = nullptr);

}  // namespace dhrta
