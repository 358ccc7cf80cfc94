#pragma once
/// \file kmeans.h
/// \brief k-means (Lloyd) with k-means++ seeding, as used by Robot Distribution
/// (Carreno et al., ICAPS 2020, Eq. 1).  Implemented in src/core/kmeans.cpp.

#include <vector>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// Result of k-means.
struct KMeansResult
{
  std::vector<Point> centroids;  ///< k entries (a region with no goal keeps its seed position)
  std::vector<int> labels;       ///< per point: index of its centroid
  int iterations = 0;            ///< Lloyd iterations run (of the chosen restart)
  double inertia = 0.0;          ///< within-region sum of squared distances
};

/// k-means (Lloyd, as used by RD, paper Eq. 1) with k-means++ seeding from a
/// std::mt19937 seeded with `seed`.  Deterministic for a given input and seed.
/// Ties go to the lowest centroid index.  An empty cluster is re-seeded with
/// the point farthest from its centroid (taken from a cluster with more than
/// one point); when there are fewer distinct points than k, the surplus
/// centroids duplicate the first centroid and stay empty (RD gives them
/// weight 0).  With restarts > 1 the seeding + Lloyd run is repeated on the
/// same RNG stream and the least-inertia result kept.  \pre k >= 1, points not empty.
KMeansResult kmeans(const std::vector<Point>& points, int k, unsigned seed, int max_iterations = 100,
                    int restarts = 1);

}  // namespace dhrta
