/// \file random_mission.cpp
/// \brief Seeded random heterogeneous missions (Table 1 of Carreno et al., ICAPS 2020).

#include "dhrta/random_mission.h"

#include <cmath>
#include <random>

namespace dhrta
{
namespace
{
double uniform01(std::mt19937& rng)
{
  return (static_cast<double>(rng()) + 0.5) / 4294967296.0;
}

/// Standard normal by Box-Muller (portable, unlike std::normal_distribution).
double normal(std::mt19937& rng)
{
  const double u = uniform01(rng), v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
}
}  // namespace

const std::vector<std::pair<std::string, double>>& table1Capabilities()
{
  static const std::vector<std::pair<std::string, double>> caps = {
      {"take-image", 10.0},         {"take-rock-sample", 30.0}, {"take-soil-sample", 30.0},
      {"identify-structure", 20.0}, {"inspect-valve", 25.0},    {"manipulate-valve", 30.0}};
  return caps;
}

const std::vector<std::vector<std::string>>& table1Robots()
{
  static const std::vector<std::vector<std::string>> robots = {
      {"take-image", "take-rock-sample", "take-soil-sample", "identify-structure", "inspect-valve",
       "manipulate-valve"},
      {"take-image", "identify-structure", "inspect-valve", "manipulate-valve"},
      {"take-image", "take-soil-sample", "inspect-valve", "manipulate-valve"},
      {"take-rock-sample", "take-soil-sample", "inspect-valve"},
      {"take-rock-sample", "take-soil-sample", "identify-structure"}};
  return robots;
}

Mission randomMission(int goals, int robots, unsigned seed, int clusters)
{
  std::mt19937 rng(seed);
  if (clusters <= 0)
    clusters = std::max(1, robots);
  const double side = 2200.0 * std::sqrt(clusters / 5.0);
  std::vector<Point> centres(clusters);
  for (Point& c : centres)
    c = {uniform01(rng) * side, uniform01(rng) * side, -50.0 - 50.0 * uniform01(rng)};
  Mission m;
  for (int r = 0; r < robots; ++r)
  {
    Robot rb;
    rb.name = "auv" + std::to_string(r + 1);
    rb.capabilities = table1Robots()[r % table1Robots().size()];
    rb.start = {side / 2.0, side / 2.0, 0.0};
    rb.speed = 1.5;
    m.robots.push_back(rb);
  }
  const auto& caps = table1Capabilities();
  for (int g = 0; g < goals; ++g)
  {
    const Point& c = centres[rng() % centres.size()];
    const auto& cap = caps[rng() % caps.size()];
    Goal gl;
    gl.name = "g" + std::to_string(g);
    gl.type = cap.first;
    gl.waypoint = "wp" + std::to_string(g);
    gl.position = {c.x + 80.0 * normal(rng), c.y + 80.0 * normal(rng), c.z + 5.0 * normal(rng)};
    gl.capability = cap.first;
    gl.duration = cap.second;
    m.goals.push_back(gl);
  }
  return m;
}

}  // namespace dhrta
