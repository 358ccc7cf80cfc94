#pragma once
/// \file assignment.h
/// \brief Optimal robot<->region assignment of Robot Distribution (Carreno et al.,
/// ICAPS 2020, Eq. 2): Hungarian / Kuhn-Munkres.  Implemented in src/core/hungarian.cpp.

#include <vector>

namespace dhrta
{

/// Optimal assignment (Hungarian / Kuhn-Munkres, O(n^2 m)) on a rectangular
/// weight matrix rows x cols, maximising the sum of the chosen weights
/// (paper Eq. 2).  Returns per row the chosen column, or -1 when there are
/// more rows than columns and the row got none.  Every column is used at most once.
std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weights);

}  // namespace dhrta
