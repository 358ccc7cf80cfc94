/// \file navigation_bench.cpp
/// \brief `rosrun auv_sim navigation_bench --waypoints N --structures M [--seed S]`
///
/// Builds a seeded random world (structures placed apart, half of the waypoints at an
/// inspection stand-off beside a structure and below its top, the rest in open water),
/// computes the full N x N matrix with the navigation core (no ROS master), then again
/// from the cache.  Baseline measured in the same run: the straight 3-D line between
/// the points (how many of those lines cross a structure or are steeper than the climb
/// limit, and the mean ratio matrix length / straight length).  Last line: JSON.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "auv_sim/navigation.h"

using namespace auv_sim::nav;

namespace
{
struct Args
{
  int waypoints = 50, structures = 10;
  unsigned seed = 1;
  double area = 1000.0, seabed = -60.0, budget = 0.5;
  double speed = 1.5, radius = 8.0, pitch = 0.35;
  double check_resolution = 0.25;
  bool json = false;
};

const char* kSynopsis =
    "usage: navigation_bench [--waypoints N] [--structures M] [--seed S] [--area M]\n"
    "                        [--seabed Z] [--budget S] [--speed V] [--radius R] [--pitch RAD]\n"
    "                        [--check-resolution M] [--json] [--version] [-h]\n";

const char* kHelp =
    "\n"
    "Times the navigation core's full N x N distance matrix (then again from its cache) on\n"
    "a seeded random world; the baseline, measured in the same run, is the straight line.\n"
    "\n"
    "  --waypoints N           waypoints (default 50; half at a structure's stand-off)\n"
    "  --structures M          cylindrical structures (default 10)\n"
    "  --seed S                world and sampler seed (default 1)\n"
    "  --area M                side of the square area, m (default 1000)\n"
    "  --seabed Z              seabed depth, m, below -2 (default -60)\n"
    "  --budget S              sampling-planner budget per waypoint pair, s (default 0.5)\n"
    "  --speed V               vehicle speed, m/s (default 1.5)\n"
    "  --radius R              turning radius, m (default 8)\n"
    "  --pitch RAD             climb limit, rad (default 0.35)\n"
    "  --check-resolution M    collision-check step, m (default 0.25)\n"
    "  --json                  stdout is only the JSON summary (the readable lines go to\n"
    "                          stderr); without it the readable lines, then the JSON summary\n"
    "                          as the last line\n"
    "  --version               print the version and exit\n"
    "\n"
    "exit status:\n"
    "  0   timed\n"
    "  2   bad usage (the message names the argument)\n";

/// 0: parsed; 1: --help or --version answered; 2: bad usage (said on stderr).
int parse(int argc, char** argv, Args* a)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string k = argv[i];
    if (k == "-h" || k == "--help")
    {
      std::printf("%s%s", kSynopsis, kHelp);
      return 1;
    }
    if (k == "--version")
    {
      std::printf("navigation_bench %s\n", AUV_SIM_VERSION);
      return 1;
    }
    if (k == "--json")
    {
      a->json = true;
      continue;
    }
    if (i + 1 >= argc)
    {
      std::fprintf(stderr, "navigation_bench: %s needs a value (or is unknown)\n%s", k.c_str(), kSynopsis);
      return 2;
    }
    const char* v = argv[++i];
    char* end = nullptr;
    const double d = std::strtod(v, &end);
    if (end == v || *end != '\0')
    {
      std::fprintf(stderr, "navigation_bench: %s: not a number: '%s'\n%s", k.c_str(), v, kSynopsis);
      return 2;
    }
    if (k == "--waypoints") a->waypoints = static_cast<int>(d);
    else if (k == "--structures") a->structures = static_cast<int>(d);
    else if (k == "--seed") a->seed = static_cast<unsigned>(d);
    else if (k == "--area") a->area = d;
    else if (k == "--seabed") a->seabed = d;
    else if (k == "--budget") a->budget = d;
    else if (k == "--speed") a->speed = d;
    else if (k == "--radius") a->radius = d;
    else if (k == "--pitch") a->pitch = d;
    else if (k == "--check-resolution") a->check_resolution = d;
    else
    {
      std::fprintf(stderr, "navigation_bench: unknown argument '%s'\n%s", k.c_str(), kSynopsis);
      return 2;
    }
  }
  if (a->waypoints >= 0 && a->structures >= 0 && a->area > 0 && a->seabed < -2 && a->budget > 0 &&
      a->check_resolution > 0)
    return 0;
  std::fprintf(stderr, "navigation_bench: counts must be >= 0, --area, --budget and --check-resolution > 0, "
                       "--seabed < -2\n%s", kSynopsis);
  return 2;
}

/// Whether the straight segment a-b passes through cylinder c inflated by margin m.
bool segmentHits(const NavPoint& a, const NavPoint& b, const Cylinder& c, double m)
{
  const double top = c.z_top + m, rr = c.radius + m;
  double t0 = 0.0, t1 = 1.0;  // part of the segment below the top
  const double dz = b.z - a.z;
  if (std::fabs(dz) < 1e-12)
  {
    if (a.z >= top)
      return false;
  }
  else
  {
    const double tt = (top - a.z) / dz;
    if (dz > 0) t1 = std::min(t1, tt);
    else t0 = std::max(t0, tt);
    if (t0 > t1)
      return false;
  }
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((c.x - a.x) * dx + (c.y - a.y) * dy) / l2 : 0.0;
  t = std::min(t1, std::max(t0, t));
  const double px = a.x + t * dx - c.x, py = a.y + t * dy - c.y;
  return px * px + py * py < rr * rr;
}
}  // namespace

int main(int argc, char** argv)
{
  Args a;
  const int parsed = parse(argc, argv, &a);
  if (parsed != 0)
    return parsed == 1 ? 0 : 2;
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  std::mt19937 rng(a.seed);
  auto U = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };

  NavWorld world;
  world.seabed_z = a.seabed;
  world.safety_margin = 2.0;
  world.seabed_clearance = 1.0;
  world.surface_clearance = 0.0;
  const double R = a.radius;
  for (int k = 0, tries = 0; k < a.structures && tries < 100000; ++tries)
  {
    Cylinder c;
    c.name = "bop" + std::to_string(k);
    c.radius = U(3.0, 8.0);
    c.x = U(0.0, a.area);
    c.y = U(0.0, a.area);
    c.z_top = a.seabed + U(10.0, std::min(40.0, -a.seabed - 2.0));
    bool ok = true;
    for (const Cylinder& o : world.cylinders)
      ok = ok && std::hypot(c.x - o.x, c.y - o.y) > c.radius + o.radius + 2 * world.safety_margin + 4 * R;
    if (!ok)
      continue;
    world.cylinders.push_back(c);
    ++k;
  }
  // Horizontal clearance of a point from every inflated cylinder it is below the top of.
  auto clearance = [&world](double x, double y, double z) {
    double best = 1e300;
    for (const Cylinder& c : world.cylinders)
      if (z < c.z_top + world.safety_margin)
        best = std::min(best, std::hypot(x - c.x, y - c.y) - c.radius - world.safety_margin);
    return best;
  };
  std::vector<NavPoint> pts;
  for (int k = 0, tries = 0; k < a.waypoints && tries < 100000; ++tries)
  {
    NavPoint p;
    if (k % 2 == 0 && !world.cylinders.empty())
    {
      const Cylinder& c = world.cylinders[std::uniform_int_distribution<std::size_t>(0, world.cylinders.size() - 1)(rng)];
      const double ang = U(-M_PI, M_PI), d = c.radius + world.safety_margin + U(R + 2.0, R + 30.0);
      p = NavPoint{ c.x + d * std::cos(ang), c.y + d * std::sin(ang), U(a.seabed + 2.0, c.z_top - 1.0) };
    }
    else
      p = NavPoint{ U(0.0, a.area), U(0.0, a.area), U(a.seabed + 2.0, -1.0) };
    if (clearance(p.x, p.y, p.z) < R + 2.0)
      continue;
    pts.push_back(p);
    ++k;
  }

  NavConfig cfg;
  cfg.seed = a.seed;
  cfg.time_budget = a.budget;
  cfg.check_resolution = a.check_resolution;
  Navigator nav(world, cfg);
  NavVehicle v{ "bench", a.speed, R, a.pitch };

  const auto t0 = std::chrono::steady_clock::now();
  const MatrixResult m = nav.distanceMatrix(v, pts, a.budget);
  const auto t1 = std::chrono::steady_clock::now();
  const MatrixResult m2 = nav.distanceMatrix(v, pts, a.budget);
  const auto t2 = std::chrono::steady_clock::now();
  const double matrix_s = std::chrono::duration<double>(t1 - t0).count();
  const double cached_s = std::chrono::duration<double>(t2 - t1).count();

  // Baseline: the straight line.
  const std::size_t n = pts.size();
  int blocked = 0, steep = 0, reachable = 0, below_straight = 0;
  double ratio_sum = 0.0, ratio_max = 0.0, len_sum = 0.0, straight_sum = 0.0, sampled_ratio_sum = 0.0;
  bool same = true;
  std::string max_ratio_pair = "-";
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
    {
      if (i == j)
        continue;
      const NavPoint &p = pts[i], &q = pts[j];
      const double h = std::hypot(q.x - p.x, q.y - p.y), dz = q.z - p.z;
      const double straight = std::hypot(h, dz);
      bool hit = false;
      for (const Cylinder& c : world.cylinders)
        hit = hit || segmentHits(p, q, c, world.safety_margin);
      blocked += hit;
      steep += std::fabs(dz) > std::tan(a.pitch) * h;
      const double l = m.lengths[i * n + j];
      same = same && l == m2.lengths[i * n + j];
      if (l < 0)
        continue;
      ++reachable;
      below_straight += l < straight - 1e-6;
      ratio_sum += l / straight;
      if (m.methods[i * n + j] == PlanMethod::SAMPLED)
        sampled_ratio_sum += l / straight;
      if (l / straight > ratio_max)
      {
        ratio_max = l / straight;
        char buf[160];
        std::snprintf(buf, sizeof(buf), "%zu->%zu %s, straight %.1f m (dz %.1f m), planned %.1f m", i, j,
                      toString(m.methods[i * n + j]), straight, dz, l);
        max_ratio_pair = buf;
      }
      len_sum += l;
      straight_sum += straight;
    }
  const long pairs = static_cast<long>(n) * (static_cast<long>(n) - 1);
  const double mean_ratio = reachable ? ratio_sum / reachable : 0.0;
  FILE* human = a.json ? stderr : stdout;  // --json: only the JSON line on stdout
  std::fprintf(human, "navigation_bench: %zu waypoints, %zu structures, %ld ordered pairs, seed %u: matrix %.3f s "
               "(%d direct, %d helix, %d sampled, %d unreachable); again from cache %.3f s (%d hits)\n",
               n, world.cylinders.size(), pairs, a.seed, matrix_s, m.direct, m.helix, m.sampled, m.unreachable,
               cached_s, m2.cache_hits);
  std::fprintf(human, "baseline straight line: %d of %ld pairs cross a structure, %d are steeper than the climb limit; "
               "planned / straight length: mean %.4f, max %.3f, total %.4f\n",
               blocked, pairs, steep, mean_ratio, ratio_max, straight_sum > 0 ? len_sum / straight_sum : 0.0);
  std::fprintf(human, "largest ratio: %s\n", max_ratio_pair.c_str());
  std::printf("{\"waypoints\": %zu, \"structures\": %zu, \"pairs\": %ld, \"matrix_s\": %.4f, \"unreachable\": %d, "
              "\"direct\": %d, \"helix\": %d, \"sampled\": %d, \"sampler_runs\": %ld, \"matrix_cached_s\": %.4f, "
              "\"cache_hits\": %d, \"cached_identical\": %s, \"straight_blocked\": %d, \"straight_too_steep\": %d, "
              "\"mean_length_ratio\": %.5f, \"max_length_ratio\": %.4f, \"mean_ratio_sampled\": %.4f, \"below_straight\": %d, "
              "\"seed\": %u, \"budget_s\": %.3g}\n",
              n, world.cylinders.size(), pairs, matrix_s, m.unreachable, m.direct, m.helix, m.sampled,
              nav.stats().sampler_runs, cached_s, m2.cache_hits, same ? "true" : "false", blocked, steep, mean_ratio,
              ratio_max, m.sampled ? sampled_ratio_sum / m.sampled : 0.0, below_straight, a.seed, a.budget);
  return 0;
}
