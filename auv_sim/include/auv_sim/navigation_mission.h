#pragma once
/// \file navigation_mission.h
/// \brief Build the navigation core's plain structs from a loaded auv_sim::Mission.
///
/// Header-only and field-reading only, so auv_nav_core does not depend on the mission
/// loader; link auv_mission where loadMission() is called (node, bench).

#include "auv_sim/mission.h"
#include "auv_sim/navigation.h"

namespace auv_sim
{
namespace nav
{

/// Planner limits of one mission vehicle.
inline NavVehicle navVehicle(const VehicleSpec& spec)
{
  NavVehicle v;
  v.name = spec.name;
  v.speed = spec.speed;
  v.turning_radius = spec.turning_radius;
  v.max_pitch = spec.max_pitch;
  return v;
}

/// The mission's seabed, safety margin and structures (cylinders standing on the seabed).
inline NavWorld navWorld(const Mission& mission, double seabed_clearance = 1.0,
                         double surface_clearance = 0.0)
{
  NavWorld w;
  w.seabed_z = mission.seabed_z;
  w.safety_margin = mission.safety_margin;
  w.seabed_clearance = seabed_clearance;
  w.surface_clearance = surface_clearance;
  for (const Structure& s : mission.structures)
  {
    Cylinder c;
    c.name = s.name;
    c.x = s.x;
    c.y = s.y;
    c.radius = s.radius;
    c.z_top = mission.seabed_z + s.height;
    w.cylinders.push_back(c);
  }
  return w;
}

}  // namespace nav
}  // namespace auv_sim
