/// \file mission.cpp
/// \brief Mission YAML loader of auv_sim (see mission.h); plain yaml-cpp, no ROS.
///
/// Every problem is reported as MissionError "FILE:LINE: FIELD: problem", LINE being
/// 1-based (yaml-cpp's Mark().line + 1) and FIELD a path such as
/// `vehicles[1].speed`.  Keys auv_sim does not know (goals, planner, settings, ...)
/// are ignored: the same file also feeds the mission coordinator.

#include "auv_sim/mission.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <dhrta_yaml/field_reader.h>
#include <yaml-cpp/yaml.h>

namespace auv_sim
{

namespace
{
/// The element of `items` whose `name` is `name`, or nullptr.
template <typename T>
const T* findByName(const std::vector<T>& items, const std::string& name)
{
  for (const auto& item : items)
    if (item.name == name)
      return &item;
  return nullptr;
}
}  // namespace

const Waypoint* Mission::findWaypoint(const std::string& name) const { return findByName(waypoints, name); }
const VehicleSpec* Mission::findVehicle(const std::string& name) const { return findByName(vehicles, name); }
const Structure* Mission::findStructure(const std::string& name) const { return findByName(structures, name); }
const Dock* Mission::findDock(const std::string& name) const { return findByName(docks, name); }
const SurfacePoint* Mission::findSurfacePoint(const std::string& name) const
{
  return findByName(surface_points, name);
}

bool isPddlIdentifier(const std::string& name)
{
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])))
    return false;
  for (char c : name)
  {
    const auto u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '-' || c == '_'))
      return false;
  }
  return true;
}

namespace
{

/// The mission file's fields; the typed scalars and the FILE:LINE errors are
/// dhrta_yaml::FieldReader's (a FieldError becomes a MissionError at the boundary).
class Parser : public dhrta_yaml::FieldReader
{
public:
  using FieldReader::FieldReader;

  /// The map `parent[key]`; absent -> undefined node (caller decides).
  void requireMap(const YAML::Node& n, const std::string& field) const
  {
    if (!n.IsMap())
      fail(n, field, "must be a mapping");
  }

  double getDouble(const YAML::Node& parent, const std::string& key, const std::string& field,
                   const double* def) const
  {
    const YAML::Node n = parent[key];
    if (!n)
    {
      if (def)
        return *def;
      fail(parent, field, "missing");
    }
    return finite(n, field);
  }

  double required(const YAML::Node& parent, const std::string& key, const std::string& field) const
  {
    return getDouble(parent, key, field, nullptr);
  }
  double optional(const YAML::Node& parent, const std::string& key, const std::string& field, double def) const
  {
    return getDouble(parent, key, field, &def);
  }

  std::string getString(const YAML::Node& parent, const std::string& key, const std::string& field,
                        const std::string* def = nullptr) const
  {
    const YAML::Node n = parent[key];
    if (!n)
    {
      if (def)
        return *def;
      fail(parent, field, "missing");
    }
    return string(n, field);
  }

  std::string getName(const YAML::Node& parent, const std::string& field, std::set<std::string>& seen,
                      const std::string& kind) const
  {
    const std::string name = getString(parent, "name", field + ".name");
    if (!isPddlIdentifier(name))
      fail(parent["name"], field + ".name",
           "'" + name + "' is not a valid PDDL identifier (letter first, then letters, digits, '-', '_')");
    if (!seen.insert(name).second)
      fail(parent["name"], field + ".name", "duplicate name '" + name + "' (" + kind + ")");
    return name;
  }

  void positive(const YAML::Node& parent, const std::string& key, const std::string& field, double v) const
  {
    if (!(v > 0.0))
      fail(parent[key] ? parent[key] : parent, field, "must be > 0");
  }
  void nonNegative(const YAML::Node& parent, const std::string& key, const std::string& field, double v) const
  {
    if (v < 0.0)
      fail(parent[key] ? parent[key] : parent, field, "must be >= 0");
  }

  /// A sequence at root[key]; absent -> empty (when optional).
  YAML::Node sequence(const YAML::Node& root, const std::string& key, bool required_key) const
  {
    const YAML::Node n = root[key];
    if (!n || n.IsNull())
    {
      if (required_key)
        fail(root, key, "missing (a list is required)");
      return YAML::Node(YAML::NodeType::Sequence);
    }
    if (!n.IsSequence())
      fail(n, key, "must be a list");
    return n;
  }

};

std::string indexed(const std::string& key, std::size_t i)
{
  return key + "[" + std::to_string(i) + "]";
}

}  // namespace

namespace
{
Mission parseRoot(const Parser& p, const YAML::Node& root);
}  // namespace

Mission parseMission(const std::string& yaml_text, const std::string& source)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(yaml_text);
  }
  catch (const YAML::Exception& e)
  {
    std::ostringstream os;
    os << source << ":" << (e.mark.line >= 0 ? e.mark.line + 1 : 0) << ": (yaml): " << e.msg;
    throw MissionError(os.str());
  }
  try
  {
    return parseRoot(Parser(source), root);
  }
  catch (const dhrta_yaml::FieldError& e)
  {
    throw MissionError(e.what());
  }
}

namespace
{
Mission parseRoot(const Parser& p, const YAML::Node& root)
{
  if (!root.IsMap())
    p.fail(root, "(root)", "must be a mapping");

  Mission m;
  std::set<std::string> names;  // every name is a PDDL object of one problem: one namespace
  const YAML::Node mn = root["mission"];
  if (mn)
  {
    p.requireMap(mn, "mission");
    const std::string empty;
    m.name = p.getString(mn, "name", "mission.name", &empty);
    if (!m.name.empty() && !isPddlIdentifier(m.name))
      p.fail(mn["name"], "mission.name", "'" + m.name + "' is not a valid PDDL identifier");
    m.seabed_z = p.optional(mn, "seabed_z", "mission.seabed_z", m.seabed_z);
    if (!(m.seabed_z < 0.0))
      p.fail(mn["seabed_z"], "mission.seabed_z", "must be < 0 (z up, surface z = 0)");
    m.safety_margin = p.optional(mn, "safety_margin", "mission.safety_margin", m.safety_margin);
    p.nonNegative(mn, "safety_margin", "mission.safety_margin", m.safety_margin);
  }

  auto checkDepth = [&](const YAML::Node& at, const std::string& field, double z) {
    if (z > 0.0)
      p.fail(at, field, "must be <= 0 (above the sea surface)");
    if (z < m.seabed_z)
      p.fail(at, field, "must be >= seabed_z (" + std::to_string(m.seabed_z) + ")");
  };

  // Vehicles.
  {
    const YAML::Node seq = p.sequence(root, "vehicles", true);
    if (seq.size() == 0)
      p.fail(seq, "vehicles", "at least one vehicle is required");
    for (std::size_t i = 0; i < seq.size(); ++i)
    {
      const YAML::Node n = seq[i];
      const std::string f = indexed("vehicles", i);
      p.requireMap(n, f);
      VehicleSpec v;
      v.name = p.getName(n, f, names, "vehicle");
      if (const YAML::Node caps = n["capabilities"])
      {
        if (!caps.IsSequence())
          p.fail(caps, f + ".capabilities", "must be a list of names");
        for (std::size_t k = 0; k < caps.size(); ++k)
        {
          const std::string cf = f + ".capabilities[" + std::to_string(k) + "]";
          if (!caps[k].IsScalar())
            p.fail(caps[k], cf, "must be a name");
          if (!isPddlIdentifier(caps[k].Scalar()))
            p.fail(caps[k], cf, "'" + caps[k].Scalar() + "' is not a valid PDDL identifier");
          v.capabilities.push_back(caps[k].Scalar());
        }
      }
      if (const YAML::Node st = n["start"])
      {
        p.requireMap(st, f + ".start");
        v.x = p.required(st, "x", f + ".start.x");
        v.y = p.required(st, "y", f + ".start.y");
        v.z = p.optional(st, "z", f + ".start.z", v.z);
        checkDepth(st["z"] ? st["z"] : st, f + ".start.z", v.z);
        v.yaw = p.optional(st, "yaw", f + ".start.yaw", v.yaw);
      }
      else
        p.fail(n, f + ".start", "missing");
      v.speed = p.optional(n, "speed", f + ".speed", v.speed);
      p.positive(n, "speed", f + ".speed", v.speed);
      v.max_yaw_rate = p.optional(n, "max_yaw_rate", f + ".max_yaw_rate", v.max_yaw_rate);
      p.positive(n, "max_yaw_rate", f + ".max_yaw_rate", v.max_yaw_rate);
      v.turning_radius = p.optional(n, "turning_radius", f + ".turning_radius", v.turning_radius);
      p.positive(n, "turning_radius", f + ".turning_radius", v.turning_radius);
      v.max_pitch = p.optional(n, "max_pitch", f + ".max_pitch", v.max_pitch);
      p.positive(n, "max_pitch", f + ".max_pitch", v.max_pitch);
      if (v.max_pitch >= M_PI / 2.0)
        p.fail(n["max_pitch"], f + ".max_pitch", "must be < pi/2 (Euler-angle singularity)");
      v.max_depth_rate = p.optional(n, "max_depth_rate", f + ".max_depth_rate", v.max_depth_rate);
      p.positive(n, "max_depth_rate", f + ".max_depth_rate", v.max_depth_rate);
      if (const YAML::Node e = n["energy"])
      {
        const std::string ef = f + ".energy";
        p.requireMap(e, ef);
        v.energy.capacity = p.optional(e, "capacity", ef + ".capacity", v.energy.capacity);
        p.positive(e, "capacity", ef + ".capacity", v.energy.capacity);
        v.energy.initial = p.optional(e, "initial", ef + ".initial", v.energy.capacity);
        p.nonNegative(e, "initial", ef + ".initial", v.energy.initial);
        if (v.energy.initial > v.energy.capacity)
          p.fail(e["initial"], ef + ".initial", "must be <= capacity");
        v.energy.per_metre = p.optional(e, "per_metre", ef + ".per_metre", v.energy.per_metre);
        p.nonNegative(e, "per_metre", ef + ".per_metre", v.energy.per_metre);
        v.energy.per_action_second =
            p.optional(e, "per_action_second", ef + ".per_action_second", v.energy.per_action_second);
        p.nonNegative(e, "per_action_second", ef + ".per_action_second", v.energy.per_action_second);
      }
      m.vehicles.push_back(v);
    }
  }

  // Waypoints.
  {
    const YAML::Node seq = p.sequence(root, "waypoints", false);
    for (std::size_t i = 0; i < seq.size(); ++i)
    {
      const YAML::Node n = seq[i];
      const std::string f = indexed("waypoints", i);
      p.requireMap(n, f);
      Waypoint w;
      w.name = p.getName(n, f, names, "point");
      w.x = p.required(n, "x", f + ".x");
      w.y = p.required(n, "y", f + ".y");
      w.z = p.required(n, "z", f + ".z");
      checkDepth(n["z"], f + ".z", w.z);
      m.waypoints.push_back(w);
    }
  }

  // Structures and their valves.
  {
    const YAML::Node seq = p.sequence(root, "structures", false);
    for (std::size_t i = 0; i < seq.size(); ++i)
    {
      const YAML::Node n = seq[i];
      const std::string f = indexed("structures", i);
      p.requireMap(n, f);
      Structure s;
      s.name = p.getName(n, f, names, "point");
      s.x = p.required(n, "x", f + ".x");
      s.y = p.required(n, "y", f + ".y");
      s.radius = p.optional(n, "radius", f + ".radius", s.radius);
      p.positive(n, "radius", f + ".radius", s.radius);
      s.height = p.optional(n, "height", f + ".height", s.height);
      p.positive(n, "height", f + ".height", s.height);
      if (const YAML::Node vs = n["valves"])
      {
        if (!vs.IsSequence())
          p.fail(vs, f + ".valves", "must be a list");
        for (std::size_t k = 0; k < vs.size(); ++k)
        {
          const std::string vf = f + ".valves[" + std::to_string(k) + "]";
          p.requireMap(vs[k], vf);
          Valve v;
          v.name = p.getName(vs[k], vf, names, "point");
          const std::string closed = "closed";
          v.state = p.getString(vs[k], "state", vf + ".state", &closed);
          if (v.state != "open" && v.state != "closed")
            p.fail(vs[k]["state"], vf + ".state", "must be 'open' or 'closed', got '" + v.state + "'");
          s.valves.push_back(v);
        }
      }
      m.structures.push_back(s);
    }
  }

  // Docks and surface points reference waypoints.
  const auto waypointRef = [&](const YAML::Node& n, const std::string& f) {
    const std::string w = p.getString(n, "waypoint", f + ".waypoint");
    if (!m.findWaypoint(w))
      p.fail(n["waypoint"], f + ".waypoint", "unknown waypoint '" + w + "'");
    return w;
  };
  {
    const YAML::Node seq = p.sequence(root, "docks", false);
    for (std::size_t i = 0; i < seq.size(); ++i)
    {
      const YAML::Node n = seq[i];
      const std::string f = indexed("docks", i);
      p.requireMap(n, f);
      Dock d;
      d.name = p.getName(n, f, names, "point");
      d.waypoint = waypointRef(n, f);
      d.rate = p.optional(n, "rate", f + ".rate", d.rate);
      p.positive(n, "rate", f + ".rate", d.rate);
      m.docks.push_back(d);
    }
  }
  {
    const YAML::Node seq = p.sequence(root, "surface_points", false);
    for (std::size_t i = 0; i < seq.size(); ++i)
    {
      const YAML::Node n = seq[i];
      const std::string f = indexed("surface_points", i);
      p.requireMap(n, f);
      SurfacePoint s;
      s.name = p.getName(n, f, names, "point");
      s.waypoint = waypointRef(n, f);
      m.surface_points.push_back(s);
    }
  }
  return m;
}
}  // namespace

Mission loadMission(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw MissionError(path + ":0: (file): cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseMission(ss.str(), path);
}

}  // namespace auv_sim
