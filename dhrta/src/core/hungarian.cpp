/// \file hungarian.cpp
/// \brief Optimal robot<->region assignment of Robot Distribution (Carreno et
/// al., ICAPS 2020, Eq. 2): Hungarian algorithm (Kuhn 1955; Munkres 1957) in
/// its O(n^2 m) potentials form, on rectangular matrices.

#include "dhrta/assignment.h"

#include <limits>

namespace dhrta
{
namespace
{
/// Minimum-cost assignment of every row of an n x m cost matrix (n <= m) to a
/// distinct column.  Returns per row its column.
std::vector<int> hungarianMin(const std::vector<std::vector<double>>& cost, std::size_t n, std::size_t m)
{
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns); p[j] = row matched to column j.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  for (std::size_t i = 1; i <= n; ++i)
  {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do
    {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j)
      {
        if (used[j])
          continue;
        const double cur = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (cur < minv[j])
        {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta)
        {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j)
      {
        if (used[j])
        {
          u[p[j]] += delta;
          v[j] -= delta;
        }
        else
        {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do
    {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_col(n, -1);
  for (std::size_t j = 1; j <= m; ++j)
    if (p[j] != 0)
      row_col[p[j] - 1] = static_cast<int>(j - 1);
  return row_col;
}
}  // namespace

std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weights)
{
  const std::size_t rows = weights.size();
  if (rows == 0)
    return {};
  const std::size_t cols = weights[0].size();
  if (cols == 0)
    return std::vector<int>(rows, -1);
  if (rows <= cols)
  {
    std::vector<std::vector<double>> cost(rows, std::vector<double>(cols));
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c)
        cost[r][c] = -weights[r][c];
    return hungarianMin(cost, rows, cols);
  }
  // More rows than columns: assign every column to a distinct row.
  std::vector<std::vector<double>> cost(cols, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c)
      cost[c][r] = -weights[r][c];
  const std::vector<int> col_row = hungarianMin(cost, cols, rows);
  std::vector<int> row_col(rows, -1);
  for (std::size_t c = 0; c < cols; ++c)
    row_col[col_row[c]] = static_cast<int>(c);
  return row_col;
}

}  // namespace dhrta
