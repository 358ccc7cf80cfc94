/// \file test_mission_loader.cpp
/// \brief Mission YAML loader: defaults, the example mission, and errors that name
/// FILE:LINE: FIELD (wrong type, missing name, duplicate name, bad reference).

#include <gtest/gtest.h>

#include <string>

#include "auv_sim/mission.h"

using auv_sim::MissionError;
using auv_sim::parseMission;

namespace
{

/// The message parseMission throws for `text`, or "" when it parses.
std::string errorOf(const std::string& text)
{
  try
  {
    parseMission(text, "m.yaml");
  }
  catch (const MissionError& e)
  {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(mission: {name: demo, seabed_z: -100.0}
vehicles:
  - name: auv1
    start: {x: 1, y: 2}
)";

}  // namespace

TEST(MissionLoader, MinimalMissionTakesDefaults)
{
  const auto m = parseMission(kMinimal, "m.yaml");
  ASSERT_EQ(m.vehicles.size(), 1u);
  const auto& v = m.vehicles[0];
  EXPECT_EQ(v.name, "auv1");
  EXPECT_DOUBLE_EQ(v.x, 1.0);
  EXPECT_DOUBLE_EQ(v.y, 2.0);
  EXPECT_DOUBLE_EQ(v.z, -10.0);
  EXPECT_DOUBLE_EQ(v.speed, 1.5);
  EXPECT_DOUBLE_EQ(v.energy.capacity, 1000.0);
  EXPECT_DOUBLE_EQ(m.safety_margin, 2.0);
  EXPECT_TRUE(m.waypoints.empty());
}

TEST(MissionLoader, ExampleMissionLoads)
{
  const auto m = auv_sim::loadMission(std::string(AUV_SIM_CONFIG_DIR) + "/test_mission.yaml");
  EXPECT_EQ(m.name, "sim-test");
  EXPECT_EQ(m.vehicles.size(), 3u);
  EXPECT_EQ(m.structures.size(), 2u);
  ASSERT_NE(m.findStructure("bop1"), nullptr);
  EXPECT_EQ(m.findStructure("bop1")->valves.at(1).state, "open");
  EXPECT_EQ(m.findStructure("bop2")->valves.at(0).state, "closed");  // default
  ASSERT_NE(m.findDock("dock1"), nullptr);
  EXPECT_EQ(m.findDock("dock1")->waypoint, "wp5");
  EXPECT_NE(m.findSurfacePoint("sp1"), nullptr);
  EXPECT_DOUBLE_EQ(m.findVehicle("auv2")->energy.initial, 600.0);
  EXPECT_DOUBLE_EQ(m.findVehicle("auv3")->energy.initial, 500.0);  // initial defaults to capacity
}

TEST(MissionLoader, MissingFileIsAnError)
{
  EXPECT_THROW(auv_sim::loadMission("/nonexistent/m.yaml"), MissionError);
}

TEST(MissionLoader, WrongTypeNamesLineAndField)
{
  const std::string text = std::string(kMinimal) + "    speed: fast\n";
  EXPECT_EQ(errorOf(text), "m.yaml:5: vehicles[0].speed: must be a number, got 'fast'");
}

TEST(MissionLoader, NonPositiveSpeed)
{
  const std::string text = std::string(kMinimal) + R"(  - name: auv2
    start: {x: 0, y: 0}
    speed: 0
)";
  EXPECT_EQ(errorOf(text), "m.yaml:7: vehicles[1].speed: must be > 0");
}

TEST(MissionLoader, MissingName)
{
  const std::string text = std::string(kMinimal) + "waypoints:\n  - {x: 1, y: 2, z: -3}\n";
  EXPECT_EQ(errorOf(text), "m.yaml:6: waypoints[0].name: missing");
}

TEST(MissionLoader, DuplicateName)
{
  const std::string text = std::string(kMinimal) +
                           "waypoints:\n  - {name: wp1, x: 1, y: 2, z: -3}\n  - {name: wp1, x: 1, y: 2, z: -3}\n";
  EXPECT_EQ(errorOf(text), "m.yaml:7: waypoints[1].name: duplicate name 'wp1' (point)");
}

TEST(MissionLoader, NameSharedAcrossKindsIsDuplicate)
{
  const std::string text = std::string(kMinimal) + "waypoints:\n  - {name: auv1, x: 1, y: 2, z: -3}\n";
  EXPECT_NE(errorOf(text).find("m.yaml:6: waypoints[0].name: duplicate name 'auv1'"), std::string::npos);
}

TEST(MissionLoader, InvalidIdentifier)
{
  const std::string text = std::string(kMinimal) + "waypoints:\n  - {name: 1wp, x: 1, y: 2, z: -3}\n";
  EXPECT_NE(errorOf(text).find("m.yaml:6: waypoints[0].name: '1wp' is not a valid PDDL identifier"),
            std::string::npos);
}

TEST(MissionLoader, BadReference)
{
  const std::string text = std::string(kMinimal) + "waypoints:\n  - {name: wp1, x: 1, y: 2, z: -3}\n" +
                           "docks:\n  - name: dock1\n    waypoint: wp9\n";
  EXPECT_EQ(errorOf(text), "m.yaml:9: docks[0].waypoint: unknown waypoint 'wp9'");
}

TEST(MissionLoader, DepthOutsideWater)
{
  EXPECT_EQ(errorOf(std::string(kMinimal) + "waypoints:\n  - {name: wp1, x: 1, y: 2, z: 3}\n"),
            "m.yaml:6: waypoints[0].z: must be <= 0 (above the sea surface)");
  EXPECT_NE(errorOf(std::string(kMinimal) + "waypoints:\n  - {name: wp1, x: 1, y: 2, z: -300}\n")
                .find("m.yaml:6: waypoints[0].z: must be >= seabed_z"),
            std::string::npos);
}

TEST(MissionLoader, BadValveStateAndMissingVehicles)
{
  EXPECT_EQ(errorOf(std::string(kMinimal) +
                    "structures:\n  - {name: b1, x: 0, y: 0, valves: [{name: v1, state: ajar}]}\n"),
            "m.yaml:6: structures[0].valves[0].state: must be 'open' or 'closed', got 'ajar'");
  EXPECT_EQ(errorOf("mission: {name: x}\n"), "m.yaml:1: vehicles: missing (a list is required)");
  EXPECT_EQ(errorOf("vehicles: {a: 1}\n"), "m.yaml:1: vehicles: must be a list");
}

TEST(MissionLoader, UnknownKeysAreIgnored)
{
  const std::string text = std::string(kMinimal) + "goals:\n  - {type: take-image}\nplanner: {name: x}\n";
  EXPECT_EQ(errorOf(text), "");
}

TEST(MissionLoader, InitialAboveCapacity)
{
  const std::string text = std::string(kMinimal) + "    energy: {capacity: 10, initial: 20}\n";
  EXPECT_EQ(errorOf(text), "m.yaml:5: vehicles[0].energy.initial: must be <= capacity");
}
