/// \file mission_io.cpp
/// \brief Mission YAML/JSON loading with file:line:field errors, and the JSON /
/// table output of an allocation (Carreno et al., ICAPS 2020 RD + GA).

#include "dhrta/mission_io.h"

#include <dhrta_yaml/field_reader.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

namespace dhrta
{
namespace
{
const double kInf = std::numeric_limits<double>::infinity();

/// The mission file's fields (the typed scalars and their FILE:LINE errors are
/// dhrta_yaml::FieldReader's; a FieldError is turned into a Status at the boundary).
class Parser : public dhrta_yaml::FieldReader
{
public:
  using FieldReader::FieldReader;

  Point point(const YAML::Node& n, const std::string& field) const
  {
    if (!n.IsSequence() || n.size() < 2 || n.size() > 3)
      fail(n, field, "must be [x, y, z] (or [x, y])");
    Point p;
    p.x = finite(n[0], field + ".x");
    p.y = finite(n[1], field + ".y");
    p.z = n.size() == 3 ? finite(n[2], field + ".z") : 0.0;
    return p;
  }

  /// Square matrix of travel values: null or negative = unreachable (+inf).
  std::vector<std::vector<double>> matrix(const YAML::Node& n, const std::string& field, std::size_t size) const
  {
    if (!n.IsSequence() || n.size() != size)
      fail(n, field, "must be a list of " + std::to_string(size) + " rows (one per travel waypoint)");
    std::vector<std::vector<double>> m(size, std::vector<double>(size, kInf));
    for (std::size_t i = 0; i < size; ++i)
    {
      const YAML::Node row = n[i];
      const std::string rf = field + "[" + std::to_string(i) + "]";
      if (!row.IsSequence() || row.size() != size)
        fail(row.IsDefined() ? row : n, rf, "must be a list of " + std::to_string(size) + " numbers");
      for (std::size_t j = 0; j < size; ++j)
      {
        const YAML::Node c = row[j];
        if (c.IsNull())
          continue;
        const double v = number(c, rf + "[" + std::to_string(j) + "]");
        if (std::isnan(v))
          fail(c, rf + "[" + std::to_string(j) + "]", "is NaN (use null or a negative value for unreachable)");
        m[i][j] = v < 0.0 ? kInf : v;
      }
    }
    return m;
  }

  void parse(const YAML::Node& root, MissionFile* out)
  {
    if (!root.IsMap())
      fail(root, "(top level)", "must be a mapping with 'robots' and 'goals'");
    MissionFile f;

    const YAML::Node wps = root["waypoints"];
    if (wps && !wps.IsNull())
    {
      if (!wps.IsMap())
        fail(wps, "waypoints", "must be a mapping name: [x, y, z]");
      for (const auto& kv : wps)
      {
        const std::string name = string(kv.first, "waypoints");
        f.waypoints[name] = point(kv.second, "waypoints." + name);
      }
    }

    parseSettings(root["settings"], &f.config);

    const YAML::Node robots = root["robots"];
    if (!robots || !robots.IsSequence() || robots.size() == 0)
      fail(robots ? robots : root, "robots", "must be a non-empty list of robots");
    std::set<std::string> robot_names;
    for (std::size_t i = 0; i < robots.size(); ++i)
    {
      const YAML::Node rn = robots[i];
      const std::string field = "robots[" + std::to_string(i) + "]";
      if (!rn.IsMap())
        fail(rn, field, "must be a mapping");
      Robot r;
      if (!rn["name"])
        fail(rn, field + ".name", "missing");
      r.name = string(rn["name"], field + ".name");
      if (r.name.empty())
        fail(rn["name"], field + ".name", "is empty");
      if (!robot_names.insert(r.name).second)
        fail(rn["name"], field + ".name", "duplicate robot name '" + r.name + "'");
      const YAML::Node caps = rn["capabilities"];
      if (!caps || !caps.IsSequence())
        fail(caps ? caps : rn, field + ".capabilities", "must be a list of capability names");
      if (caps.size() == 0)
        fail(caps, field + ".capabilities", "is empty (robot '" + r.name + "' has no capabilities)");
      for (std::size_t c = 0; c < caps.size(); ++c)
        r.capabilities.push_back(string(caps[c], field + ".capabilities[" + std::to_string(c) + "]"));
      if (rn["start_waypoint"])
        r.start_waypoint = string(rn["start_waypoint"], field + ".start_waypoint");
      if (rn["start"])
        r.start = point(rn["start"], field + ".start");
      else if (!r.start_waypoint.empty())
      {
        auto it = f.waypoints.find(r.start_waypoint);
        if (it == f.waypoints.end())
          fail(rn["start_waypoint"], field + ".start_waypoint",
               "'" + r.start_waypoint + "' is not in waypoints (and no start given)");
        r.start = it->second;
      }
      else
        fail(rn, field + ".start", "missing (give start: [x, y, z] or start_waypoint)");
      if (rn["speed"])
      {
        r.speed = finite(rn["speed"], field + ".speed");
        if (!(r.speed > 0.0))
          fail(rn["speed"], field + ".speed", "must be > 0");
      }
      if (rn["energy"] && !rn["energy"].IsNull())
        r.energy = energy(rn["energy"], field + ".energy");
      if (rn["data"] && !rn["data"].IsNull())
      {
        const YAML::Node dn = rn["data"];
        if (!dn.IsMap() || !dn["capacity"])
          fail(dn, field + ".data", "must be a mapping {capacity, initial}");
        r.data.capacity = finite(dn["capacity"], field + ".data.capacity");
        if (!(r.data.capacity > 0.0))
          fail(dn["capacity"], field + ".data.capacity", "must be > 0");
        if (dn["initial"])
        {
          r.data.initial = finite(dn["initial"], field + ".data.initial");
          if (r.data.initial < 0.0)
            fail(dn["initial"], field + ".data.initial", "must be >= 0");
        }
      }
      f.mission.robots.push_back(std::move(r));
    }

    const YAML::Node goals = root["goals"];
    if (!goals || !goals.IsSequence() || goals.size() == 0)
      fail(goals ? goals : root, "goals", "must be a non-empty list of goals");
    std::set<std::string> goal_names;
    for (std::size_t i = 0; i < goals.size(); ++i)
    {
      const YAML::Node gn = goals[i];
      const std::string field = "goals[" + std::to_string(i) + "]";
      if (!gn.IsMap())
        fail(gn, field, "must be a mapping");
      Goal g;
      if (!gn["name"])
        fail(gn, field + ".name", "missing");
      g.name = string(gn["name"], field + ".name");
      if (g.name.empty())
        fail(gn["name"], field + ".name", "is empty");
      if (!goal_names.insert(g.name).second)
        fail(gn["name"], field + ".name", "duplicate goal name '" + g.name + "'");
      if (gn["type"] && !gn["type"].IsNull())
        g.type = string(gn["type"], field + ".type");
      if (gn["waypoint"] && !gn["waypoint"].IsNull())
        g.waypoint = string(gn["waypoint"], field + ".waypoint");
      if (gn["capability"] && !gn["capability"].IsNull())
        g.capability = string(gn["capability"], field + ".capability");
      if (gn["position"])
        g.position = point(gn["position"], field + ".position");
      else
      {
        auto it = g.waypoint.empty() ? f.waypoints.end() : f.waypoints.find(g.waypoint);
        if (it == f.waypoints.end())
          fail(gn, field + ".position",
               "missing (give position: [x, y, z] or a waypoint listed in waypoints" +
                   (g.waypoint.empty() ? std::string(")") : ", '" + g.waypoint + "' is not)"));
        g.position = it->second;
      }
      if (!gn["duration"])
        fail(gn, field + ".duration", "missing (execution time of the task, s)");
      g.duration = finite(gn["duration"], field + ".duration");
      if (g.duration < 0.0)
        fail(gn["duration"], field + ".duration", "must be >= 0");
      if (gn["data"] && !gn["data"].IsNull())
      {
        g.data = finite(gn["data"], field + ".data");
        if (g.data < 0.0)
          fail(gn["data"], field + ".data", "must be >= 0");
      }
      if (gn["final"] && !gn["final"].IsNull())
        g.final = boolean(gn["final"], field + ".final");
      f.mission.goals.push_back(std::move(g));
    }

    const YAML::Node docks = root["recharge_points"];
    if (docks && !docks.IsNull())
    {
      if (!docks.IsSequence())
        fail(docks, "recharge_points", "must be a list of {name, position or waypoint, rate}");
      for (std::size_t i = 0; i < docks.size(); ++i)
      {
        const YAML::Node dn = docks[i];
        const std::string field = "recharge_points[" + std::to_string(i) + "]";
        if (!dn.IsMap())
          fail(dn, field, "must be a mapping");
        RechargePoint c;
        if (dn["name"])
          c.name = string(dn["name"], field + ".name");
        if (dn["position"])
          c.position = point(dn["position"], field + ".position");
        else
        {
          const std::string wp = dn["waypoint"] ? string(dn["waypoint"], field + ".waypoint") : "";
          auto it = f.waypoints.find(wp);
          if (it == f.waypoints.end())
            fail(dn, field + ".position", "missing (give position or a waypoint listed in waypoints)");
          c.position = it->second;
          if (c.name.empty())
            c.name = wp;
        }
        if (!dn["rate"])
          fail(dn, field + ".rate", "missing (energy per second)");
        c.rate = finite(dn["rate"], field + ".rate");
        if (!(c.rate > 0.0))
          fail(dn["rate"], field + ".rate", "must be > 0");
        f.mission.recharge_points.push_back(c);
      }
    }

    const YAML::Node surf = root["surface_points"];
    if (surf && !surf.IsNull())
    {
      if (!surf.IsSequence())
        fail(surf, "surface_points", "must be a list of {name, position or waypoint, duration}");
      for (std::size_t i = 0; i < surf.size(); ++i)
      {
        const YAML::Node sn = surf[i];
        const std::string field = "surface_points[" + std::to_string(i) + "]";
        if (!sn.IsMap())
          fail(sn, field, "must be a mapping");
        SurfacePoint c;
        if (sn["name"])
          c.name = string(sn["name"], field + ".name");
        if (sn["position"])
          c.position = point(sn["position"], field + ".position");
        else
        {
          const std::string wp = sn["waypoint"] ? string(sn["waypoint"], field + ".waypoint") : "";
          auto it = f.waypoints.find(wp);
          if (it == f.waypoints.end())
            fail(sn, field + ".position", "missing (give position or a waypoint listed in waypoints)");
          c.position = it->second;
          if (c.name.empty())
            c.name = wp;
        }
        if (sn["duration"])
        {
          c.duration = finite(sn["duration"], field + ".duration");
          if (c.duration < 0.0)
            fail(sn["duration"], field + ".duration", "must be >= 0");
        }
        f.mission.surface_points.push_back(c);
      }
    }

    parseTravel(root["travel"], robots, goals, &f);
    *out = std::move(f);
  }

private:
  EnergyModel energy(const YAML::Node& n, const std::string& field) const
  {
    if (!n.IsMap())
      fail(n, field, "must be a mapping {capacity, initial, per_metre, per_action_second}");
    EnergyModel e;
    if (!n["capacity"])
      fail(n, field + ".capacity", "missing");
    e.capacity = finite(n["capacity"], field + ".capacity");
    if (!(e.capacity > 0.0))
      fail(n["capacity"], field + ".capacity", "must be > 0");
    if (n["initial"])
    {
      e.initial = finite(n["initial"], field + ".initial");
      if (e.initial < 0.0 || e.initial > e.capacity)
        fail(n["initial"], field + ".initial", "must be in [0, capacity]");
    }
    for (const char* key : {"per_metre", "per_action_second", "recharge_rate"})
      if (n[key])
      {
        const double v = finite(n[key], field + "." + key);
        if (v < 0.0)
          fail(n[key], field + "." + key, "must be >= 0");
        const std::string k(key);
        (k == "per_metre" ? e.per_metre : k == "per_action_second" ? e.per_action_second : e.recharge_rate) = v;
      }
    return e;
  }

  void parseSettings(const YAML::Node& s, AllocationConfig* c) const
  {
    if (!s || s.IsNull())
      return;
    if (!s.IsMap())
      fail(s, "settings", "must be a mapping");
    if (s["gamma"])
    {
      c->gamma = number(s["gamma"], "settings.gamma");
      if (!(c->gamma >= 0.0 && c->gamma <= 1.0))
        fail(s["gamma"], "settings.gamma", "must be in [0, 1]");
    }
    if (s["k"])
    {
      const long k = integer(s["k"], "settings.k");
      if (k < 0 || k > 1000000)
        fail(s["k"], "settings.k", "must be >= 0 (0 = number of robots)");
      c->k = static_cast<int>(k);
    }
    if (s["seed"])
    {
      const long seed = integer(s["seed"], "settings.seed");
      if (seed < 0 || seed > 4294967295L)
        fail(s["seed"], "settings.seed", "must be in [0, 2^32)");
      c->seed = static_cast<unsigned>(seed);
    }
    if (s["improve"])
      c->improve = boolean(s["improve"], "settings.improve");
    if (s["improve_time_budget_s"])
    {
      c->improve_time_budget_s = finite(s["improve_time_budget_s"], "settings.improve_time_budget_s");
      if (c->improve_time_budget_s < 0.0)
        fail(s["improve_time_budget_s"], "settings.improve_time_budget_s", "must be >= 0");
    }
    if (s["improve_max_iterations"])
    {
      const long n = integer(s["improve_max_iterations"], "settings.improve_max_iterations");
      if (n < 0 || n > 100000000)
        fail(s["improve_max_iterations"], "settings.improve_max_iterations", "must be >= 0");
      c->improve_max_iterations = static_cast<int>(n);
    }
    if (s["improve_kicks"])
    {
      const long n = integer(s["improve_kicks"], "settings.improve_kicks");
      if (n < 0 || n > 100000000)
        fail(s["improve_kicks"], "settings.improve_kicks", "must be >= 0");
      c->improve_kicks = static_cast<int>(n);
    }
    if (s["kmeans_restarts"])
    {
      const long n = integer(s["kmeans_restarts"], "settings.kmeans_restarts");
      if (n < 0 || n > 1000)
        fail(s["kmeans_restarts"], "settings.kmeans_restarts", "must be in [0, 1000] (0 = auto)");
      c->kmeans_restarts = static_cast<int>(n);
    }
    if (s["kmeans_max_iterations"])
    {
      const long n = integer(s["kmeans_max_iterations"], "settings.kmeans_max_iterations");
      if (n < 1 || n > 100000000)
        fail(s["kmeans_max_iterations"], "settings.kmeans_max_iterations", "must be >= 1");
      c->kmeans_max_iterations = static_cast<int>(n);
    }
  }

  void parseTravel(const YAML::Node& t, const YAML::Node& robots, const YAML::Node& goals, MissionFile* f) const
  {
    if (!t || t.IsNull())
      return;
    if (!t.IsMap())
      fail(t, "travel", "must be a mapping with waypoints and distance");
    const YAML::Node names = t["waypoints"];
    if (!names || !names.IsSequence() || names.size() == 0)
      fail(names ? names : t, "travel.waypoints", "must be a non-empty list of waypoint names");
    TravelMatrix& m = f->travel;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < names.size(); ++i)
    {
      m.waypoints.push_back(string(names[i], "travel.waypoints[" + std::to_string(i) + "]"));
      if (!seen.insert(m.waypoints.back()).second)
        fail(names[i], "travel.waypoints[" + std::to_string(i) + "]", "duplicate waypoint '" + m.waypoints.back() + "'");
    }
    const std::size_t n = m.waypoints.size();
    const YAML::Node dist = t["distance"];
    const YAML::Node durs = t["durations"];
    if (dist && !dist.IsNull())
      m.distance = matrix(dist, "travel.distance", n);
    if (durs && !durs.IsNull())
    {
      if (!durs.IsMap())
        fail(durs, "travel.durations", "must be a mapping robot: matrix");
      for (const auto& kv : durs)
      {
        const std::string robot = string(kv.first, "travel.durations");
        bool known = false;
        for (const Robot& r : f->mission.robots)
          known = known || r.name == robot;
        if (!known)
          fail(kv.first, "travel.durations." + robot, "no robot named '" + robot + "'");
        m.durations[robot] = matrix(kv.second, "travel.durations." + robot, n);
      }
    }
    for (const Robot& r : f->mission.robots)
      if (m.distance.empty() && !m.durations.count(r.name))
        fail(t, "travel.distance", "missing (and no travel.durations for robot '" + r.name + "')");
    for (std::size_t i = 0; i < f->mission.goals.size(); ++i)
    {
      const Goal& g = f->mission.goals[i];
      if (!seen.count(g.waypoint))
        fail(goals[i], "goals[" + std::to_string(i) + "].waypoint",
             g.waypoint.empty() ? std::string("missing (required with a travel matrix)")
                                : "'" + g.waypoint + "' is not in travel.waypoints");
    }
    for (std::size_t i = 0; i < f->mission.robots.size(); ++i)
    {
      const Robot& r = f->mission.robots[i];
      if (!r.start_waypoint.empty() && !seen.count(r.start_waypoint))
        fail(robots[i]["start_waypoint"], "robots[" + std::to_string(i) + "].start_waypoint",
             "'" + r.start_waypoint + "' is not in travel.waypoints");
    }
    f->has_travel = true;
  }

};

std::string fixed1(double v);

std::vector<std::string> makespanCell(const Robot& robot, const RobotAllocation& ra)
{
  std::vector<std::string> cell = {fixed1(ra.makespan)};
  if (robot.energy.enabled())
  {
    if (!ra.energy_feasible)
      cell.push_back("energy: infeasible");
    else if (ra.recharges > 0)
      cell.push_back("incl. " + std::to_string(ra.recharges) + " recharge" + (ra.recharges > 1 ? "s" : "") + " (" +
                     fixed1(ra.recharge_time) + " s)");
  }
  return cell;
}

std::string pad(const std::string& s, std::size_t w)
{
  return s.size() >= w ? s : s + std::string(w - s.size(), ' ');
}

std::string fixed1(double v)
{
  if (!std::isfinite(v))
    return "inf";
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << v;
  return os.str();
}

}  // namespace

Status parseMissionYaml(const std::string& text, const std::string& source, MissionFile* out)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(text);
  }
  catch (const YAML::ParserException& e)
  {
    return Status::error(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  MissionFile f;
  try
  {
    Parser(source).parse(root, &f);
  }
  catch (const dhrta_yaml::FieldError& e)
  {
    return Status::error(e.what());
  }
  catch (const YAML::Exception& e)
  {
    return Status::error(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Status st = validate(f.mission, f.config);
  if (!st.ok)
    return Status::error(source + ": " + st.message);
  *out = std::move(f);
  return Status::success();
}

Status loadMissionFile(const std::string& path, MissionFile* out)
{
  std::ifstream in(path);
  if (!in)
    return Status::error(path + ": cannot read the mission file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseMissionYaml(ss.str(), path, out);
}

TravelTimeFn makeTravelTime(const MissionFile& file)
{
  if (!file.has_travel)
    return euclideanTravelTime(file.mission);
  struct Data
  {
    std::vector<long> start_idx, goal_idx;
    std::vector<Point> starts, goals;
    std::vector<double> speed;
    std::vector<const std::vector<std::vector<double>>*> durations;  // per robot, or null
    TravelMatrix matrix;
  };
  auto d = std::make_shared<Data>();
  d->matrix = file.travel;
  std::map<std::string, long> index;
  for (std::size_t i = 0; i < d->matrix.waypoints.size(); ++i)
    index[d->matrix.waypoints[i]] = static_cast<long>(i);
  for (const Robot& r : file.mission.robots)
  {
    auto it = index.find(r.start_waypoint);
    d->start_idx.push_back(r.start_waypoint.empty() || it == index.end() ? -1 : it->second);
    d->starts.push_back(r.start);
    d->speed.push_back(r.speed);
    auto du = d->matrix.durations.find(r.name);
    d->durations.push_back(du == d->matrix.durations.end() ? nullptr : &du->second);
  }
  for (const Goal& g : file.mission.goals)
  {
    auto it = index.find(g.waypoint);
    d->goal_idx.push_back(it == index.end() ? -1 : it->second);
    d->goals.push_back(g.position);
  }
  return [d](std::size_t robot, const Location& from, const Location& to) -> double {
    auto idx = [&](const Location& l) {
      return l.kind == Location::Kind::kStart ? d->start_idx[l.index] : d->goal_idx[l.index];
    };
    auto pos = [&](const Location& l) {
      return l.kind == Location::Kind::kStart ? d->starts[l.index] : d->goals[l.index];
    };
    const long a = idx(from), b = idx(to);
    if (a < 0 || b < 0)
    {
      // A start without a waypoint in the matrix: Euclidean / speed.
      const Point p = pos(from), q = pos(to);
      const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
      return std::sqrt(dx * dx + dy * dy + dz * dz) / d->speed[robot];
    }
    if (a == b)
      return 0.0;
    if (d->durations[robot])
      return (*d->durations[robot])[a][b];
    return d->matrix.distance[a][b] / d->speed[robot];
  };
}

std::string jsonNumber(double v)
{
  if (!std::isfinite(v))
    return "null";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string jsonString(const std::string& s)
{
  std::string out = "\"";
  for (unsigned char c : s)
  {
    switch (c)
    {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20)
        {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        }
        else
          out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string allocationToJson(const Mission& mission, const Allocation& a, double allocation_s,
                             const AllocationConfig* config)
{
  std::ostringstream os;
  const Distribution& d = a.distribution;
  os << "{\"robots\": [";
  for (std::size_t r = 0; r < mission.robots.size(); ++r)
  {
    const RobotAllocation& ra = a.robots[r];
    const int region = r < d.robot_region.size() ? d.robot_region[r] : -1;
    const int first = r < d.first_goal.size() ? d.first_goal[r] : -1;
    os << (r ? ", " : "") << "{\"name\": " << jsonString(mission.robots[r].name) << ", \"region\": ";
    if (region < 0)
      os << "null";
    else
      os << region;
    os << ", \"first_goal\": " << (first < 0 ? std::string("null") : jsonString(mission.goals[first].name))
       << ", \"goals\": [";
    for (std::size_t i = 0; i < ra.goals.size(); ++i)
      os << (i ? ", " : "") << jsonString(mission.goals[ra.goals[i]].name);
    os << "], \"makespan\": " << jsonNumber(ra.makespan) << ", \"travel\": " << jsonNumber(ra.travel);
    if (mission.robots[r].energy.enabled())
      os << ", \"recharges\": " << ra.recharges << ", \"recharge_s\": " << jsonNumber(ra.recharge_time)
         << ", \"energy_feasible\": " << (ra.energy_feasible ? "true" : "false");
    if (mission.robots[r].data.enabled() && !mission.surface_points.empty())
      os << ", \"broadcasts\": " << ra.broadcasts << ", \"broadcast_s\": " << jsonNumber(ra.broadcast_time);
    os << "}";
  }
  os << "], \"goal_region\": {";
  for (std::size_t g = 0; g < mission.goals.size() && g < d.goal_region.size(); ++g)
    os << (g ? ", " : "") << jsonString(mission.goals[g].name) << ": " << d.goal_region[g];
  os << "}, \"regions\": [";
  for (std::size_t c = 0; c < d.centroids.size(); ++c)
    os << (c ? ", " : "") << "[" << jsonNumber(d.centroids[c].x) << ", " << jsonNumber(d.centroids[c].y) << ", "
       << jsonNumber(d.centroids[c].z) << "]";
  os << "], \"weights\": [";
  for (std::size_t r = 0; r < d.weights.size(); ++r)
  {
    os << (r ? ", " : "") << "[";
    for (std::size_t s = 0; s < d.weights[r].size(); ++s)
      os << (s ? ", " : "") << d.weights[r][s];
    os << "]";
  }
  os << "], \"unallocated\": [";
  for (std::size_t i = 0; i < a.unallocated.size(); ++i)
    os << (i ? ", " : "") << "{\"goal\": " << jsonString(mission.goals[a.unallocated[i].goal].name)
       << ", \"reason\": " << jsonString(a.unallocated[i].reason) << "}";
  const ImprovementStats& im = a.improvement;
  os << "], \"estimated_makespan_before_improvement\": " << jsonNumber(a.makespan_before_improvement)
     << ", \"estimated_makespan\": " << jsonNumber(a.makespan) << ", \"improvement\": {\"ran\": "
     << (a.improvement_ran ? "true" : "false") << ", \"iterations\": "
     << im.iterations << ", \"relocations\": " << im.relocations << ", \"swaps\": " << im.swaps
     << ", \"reversals\": " << im.reversals << ", \"kicks\": " << im.kicks
     << ", \"kicks_improved\": " << im.kicks_improved << ", \"local_optimum\": " << (im.local_optimum ? "true" : "false")
     << ", \"budget_exhausted\": " << (im.budget_exhausted ? "true" : "false")
     << ", \"seconds\": " << jsonNumber(im.seconds) << "}";
  if (config)
    os << ", \"settings\": {\"gamma\": " << jsonNumber(config->gamma) << ", \"k\": " << config->k
       << ", \"regions\": " << d.centroids.size() << ", \"seed\": " << config->seed
       << ", \"improve\": " << (config->improve ? "true" : "false")
       << ", \"improve_time_budget_s\": " << jsonNumber(config->improve_time_budget_s)
       << ", \"improve_max_iterations\": " << config->improve_max_iterations
       << ", \"improve_kicks\": " << config->improve_kicks << "}";
  os << ", \"allocation_s\": " << jsonNumber(allocation_s) << "}";
  return os.str();
}

std::string allocationTable(const Mission& mission, const Allocation& a)
{
  const Distribution& d = a.distribution;
  // Cells are lists of lines: long capability and goal lists wrap.
  using Cell = std::vector<std::string>;
  auto wrap = [](const std::vector<std::string>& words, const std::string& sep, std::size_t width) {
    Cell lines;
    std::string cur;
    for (std::size_t i = 0; i < words.size(); ++i)
    {
      const std::string w = words[i] + (i + 1 < words.size() ? sep : "");
      if (!cur.empty() && cur.size() + w.size() > width)
      {
        lines.push_back(cur);
        cur.clear();
      }
      cur += w;
    }
    if (!cur.empty() || lines.empty())
      lines.push_back(cur.empty() ? "-" : cur);
    for (std::string& l : lines)
      while (!l.empty() && l.back() == ' ')
        l.pop_back();
    return lines;
  };
  std::vector<std::vector<Cell>> rows;
  rows.push_back({{"robot"}, {"capabilities"}, {"region"}, {"first goal"}, {"goals in order"}, {"est. makespan (s)"}});
  for (std::size_t r = 0; r < mission.robots.size(); ++r)
  {
    const RobotAllocation& ra = a.robots[r];
    const int region = r < d.robot_region.size() ? d.robot_region[r] : -1;
    const int first = r < d.first_goal.size() ? d.first_goal[r] : -1;
    std::vector<std::string> names;
    for (std::size_t g : ra.goals)
      names.push_back(mission.goals[g].name);
    rows.push_back({{mission.robots[r].name}, wrap(mission.robots[r].capabilities, ", ", 40),
                    {region < 0 ? "-" : std::to_string(region)}, {first < 0 ? "-" : mission.goals[first].name},
                    wrap(names, " ", 60), makespanCell(mission.robots[r], ra)});
  }
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c)
      for (const std::string& l : row[c])
        width[c] = std::max(width[c], l.size());
  std::ostringstream os;
  std::string rule;
  for (std::size_t c = 0; c < width.size(); ++c)
    rule += (c ? "-+-" : "") + std::string(width[c], '-');
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    std::size_t height = 0;
    for (const Cell& cell : rows[i])
      height = std::max(height, cell.size());
    for (std::size_t h = 0; h < height; ++h)
    {
      std::string line;
      for (std::size_t c = 0; c < rows[i].size(); ++c)
      {
        const std::string text = h < rows[i][c].size() ? rows[i][c][h] : "";
        line += (c ? " | " : "") + (c + 1 == rows[i].size() ? text : pad(text, width[c]));
      }
      while (!line.empty() && line.back() == ' ')
        line.pop_back();
      os << line << "\n";
    }
    if (i + 1 < rows.size())
      os << rule << "\n";
  }
  os << "\nregions (k-means centroids, goals per region):\n";
  std::vector<int> per_region(d.centroids.size(), 0);
  for (int s : d.goal_region)
    if (s >= 0 && static_cast<std::size_t>(s) < per_region.size())
      ++per_region[s];
  for (std::size_t s = 0; s < d.centroids.size(); ++s)
    os << "  " << s << ": (" << fixed1(d.centroids[s].x) << ", " << fixed1(d.centroids[s].y) << ", "
       << fixed1(d.centroids[s].z) << ")  " << per_region[s] << (per_region[s] == 1 ? " goal\n" : " goals\n");
  os << "\nunallocated goals:" << (a.unallocated.empty() ? " none" : "") << "\n";
  for (const Unallocated& u : a.unallocated)
    os << "  " << mission.goals[u.goal].name << ": " << u.reason << "\n";
  os << "\nestimated mission makespan: " << fixed1(a.makespan_before_improvement) << " s after GA, ";
  if (!a.improvement_ran)
    os << "improvement off";
  else
    os << fixed1(a.makespan) << " s after improvement";
  if (a.improvement_ran)
    os << " (" << a.improvement.iterations << " moves: " << a.improvement.relocations << " relocations, "
       << a.improvement.swaps << " swaps, " << a.improvement.reversals << " reversals; "
       << (a.improvement.budget_exhausted ? "time budget reached" : a.improvement.local_optimum ? "local optimum"
                                                                                                 : "iteration cap")
       << ")";
  os << "\n";
  return os.str();
}

}  // namespace dhrta
