#pragma once
/// \file random_mission.h
/// \brief Seeded random heterogeneous missions for benchmarks and tests: the
/// fleet repeats the robot capability sets of Table 1 of Carreno et al.
/// (ICAPS 2020), goals lie in clusters (like BOP structures) and need one of
/// its six capabilities, with Table 1's execution times.

#include "dhrta/allocation.h"

#include <string>
#include <vector>

namespace dhrta
{

/// The six capabilities of Table 1 and their execution times (s).
const std::vector<std::pair<std::string, double>>& table1Capabilities();

/// The capability sets of robots R1..R5 of Table 1.
const std::vector<std::vector<std::string>>& table1Robots();

/// A mission of `goals` goals in max(1, clusters) clusters (clusters <= 0:
/// one per robot) over a square of side ~2.2 km * sqrt(clusters / 5), and
/// `robots` robots cycling through Table 1's R1..R5, all starting at the
/// centre, speed 1.5 m/s.  Same arguments, same mission (portable: only
/// raw std::mt19937 draws are used).
Mission randomMission(int goals, int robots, unsigned seed, int clusters = 0);

}  // namespace dhrta
