/// \file kmeans.cpp
/// \brief k-means with k-means++ seeding, the clustering step of Robot
/// Distribution (Carreno et al., ICAPS 2020, Eq. 1).

#include "dhrta/kmeans.h"

#include <algorithm>
#include <cassert>
#include <random>

namespace dhrta
{
namespace
{
double sqDist(const Point& a, const Point& b)
{
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

/// Uniform double in [0, 1) from one 32-bit mt19937 draw: portable across
/// standard libraries (std::uniform_real_distribution is not).
double uniform01(std::mt19937& rng)
{
  return static_cast<double>(rng()) / 4294967296.0;
}

/// Nearest centroid, ties to the lowest index.
int nearest(const Point& p, const std::vector<Point>& centroids, double* d2_out)
{
  int best = 0;
  double best_d2 = sqDist(p, centroids[0]);
  for (std::size_t c = 1; c < centroids.size(); ++c)
  {
    const double d2 = sqDist(p, centroids[c]);
    if (d2 < best_d2)
    {
      best_d2 = d2;
      best = static_cast<int>(c);
    }
  }
  if (d2_out)
    *d2_out = best_d2;
  return best;
}
}  // namespace

namespace
{
KMeansResult kmeansOnce(const std::vector<Point>& points, int k, std::mt19937& rng, int max_iterations)
{
  const std::size_t n = points.size();
  KMeansResult res;

  // k-means++ seeding (Arthur & Vassilvitskii 2007).
  res.centroids.reserve(k);
  res.centroids.push_back(points[rng() % n]);
  std::vector<double> d2(n);
  for (std::size_t i = 0; i < n; ++i)
    d2[i] = sqDist(points[i], res.centroids[0]);
  while (static_cast<int>(res.centroids.size()) < k)
  {
    double total = 0.0;
    for (double v : d2)
      total += v;
    if (!(total > 0.0))
    {
      // Fewer distinct points than k: the surplus regions duplicate the first
      // centroid; ties go to the lowest index, so they stay empty.
      while (static_cast<int>(res.centroids.size()) < k)
        res.centroids.push_back(res.centroids[0]);
      break;
    }
    const double target = uniform01(rng) * total;
    double acc = 0.0;
    std::size_t pick = n;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (d2[i] <= 0.0)
        continue;
      acc += d2[i];
      pick = i;  // last point with positive weight guards against rounding
      if (acc > target)
        break;
    }
    res.centroids.push_back(points[pick]);
    for (std::size_t i = 0; i < n; ++i)
      d2[i] = std::min(d2[i], sqDist(points[i], res.centroids.back()));
  }

  // Lloyd iterations.
  res.labels.assign(n, -1);
  std::vector<double> dist(n);
  std::vector<int> count(k);
  for (int it = 0; it < std::max(1, max_iterations); ++it)
  {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i)
    {
      const int c = nearest(points[i], res.centroids, &dist[i]);
      if (c != res.labels[i])
      {
        res.labels[i] = c;
        changed = true;
      }
    }
    // Empty clusters: move the point farthest from its centroid (from a
    // cluster of more than one point, at positive distance) into it.
    std::fill(count.begin(), count.end(), 0);
    for (int l : res.labels)
      ++count[l];
    for (int c = 0; c < k; ++c)
    {
      if (count[c] > 0)
        continue;
      std::size_t far = n;
      for (std::size_t i = 0; i < n; ++i)
        if (count[res.labels[i]] > 1 && dist[i] > 0.0 && (far == n || dist[i] > dist[far]))
          far = i;
      if (far == n)
        continue;  // nothing to move: the region stays empty
      --count[res.labels[far]];
      res.labels[far] = c;
      ++count[c];
      dist[far] = 0.0;
      res.centroids[c] = points[far];
      changed = true;
    }
    res.iterations = it + 1;
    if (!changed && it > 0)
      break;
    // Update step: means of non-empty clusters.
    std::vector<Point> sum(k);
    for (std::size_t i = 0; i < n; ++i)
    {
      Point& s = sum[res.labels[i]];
      s.x += points[i].x;
      s.y += points[i].y;
      s.z += points[i].z;
    }
    for (int c = 0; c < k; ++c)
      if (count[c] > 0)
        res.centroids[c] = {sum[c].x / count[c], sum[c].y / count[c], sum[c].z / count[c]};
    if (!changed)
      break;
  }
  res.inertia = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    res.inertia += sqDist(points[i], res.centroids[res.labels[i]]);
  return res;
}
}  // namespace

KMeansResult kmeans(const std::vector<Point>& points, int k, unsigned seed, int max_iterations, int restarts)
{
  assert(k >= 1 && !points.empty());
  std::mt19937 rng(seed);
  KMeansResult best = kmeansOnce(points, k, rng, max_iterations);
  for (int r = 1; r < restarts; ++r)
  {
    KMeansResult next = kmeansOnce(points, k, rng, max_iterations);
    if (next.inertia < best.inertia)
      best = std::move(next);
  }
  return best;
}

}  // namespace dhrta
