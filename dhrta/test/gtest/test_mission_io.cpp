/// \file test_mission_io.cpp
/// \brief gtests of the mission file loader (errors name file:line:field), the
/// travel matrix, the JSON/table output and the shipped experiment1.yaml.

#include "dhrta/mission_io.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using namespace dhrta;

namespace
{
const char* kGood = R"(robots:
  - name: auv1
    capabilities: [take-image, inspect-valve]
    start: [0, 0, 0]
    speed: 2.0
  - name: auv2
    capabilities: [inspect-valve]
    start_waypoint: dock
goals:
  - name: img_poi1
    type: take-image
    waypoint: poi1
    capability: take-image
    duration: 10
  - name: valve_poi2
    waypoint: poi2
    position: [30, 40, 0]
    capability: inspect-valve
    duration: 25
  - {name: any_poi1, waypoint: poi1, duration: 0}
waypoints: {poi1: [100, 0, -10], dock: [0, 50, 0]}
settings: {gamma: 0.3, k: 2, seed: 7, improve: false, improve_time_budget_s: 0.5}
)";

/// The error of parsing `text`, or "<ok>".
std::string errorOf(const std::string& text)
{
  MissionFile f;
  const Status s = parseMissionYaml(text, "m.yaml", &f);
  return s.ok ? "<ok>" : s.message;
}

/// kGood with `from` replaced by `to` (must occur).
std::string edit(const std::string& from, const std::string& to)
{
  std::string s = kGood;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}
}  // namespace

TEST(MissionIo, ParsesAGoodMission)
{
  MissionFile f;
  const Status s = parseMissionYaml(kGood, "m.yaml", &f);
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_EQ(f.mission.robots.size(), 2u);
  ASSERT_EQ(f.mission.goals.size(), 3u);
  EXPECT_EQ(f.mission.robots[0].capabilities, (std::vector<std::string>{"take-image", "inspect-valve"}));
  EXPECT_EQ(f.mission.robots[0].speed, 2.0);
  EXPECT_EQ(f.mission.robots[1].speed, 1.0);  // default
  EXPECT_EQ(f.mission.robots[1].start_waypoint, "dock");
  EXPECT_EQ(f.mission.robots[1].start.y, 50.0);  // from waypoints
  EXPECT_EQ(f.mission.goals[0].position.x, 100.0);
  EXPECT_EQ(f.mission.goals[0].position.z, -10.0);
  EXPECT_EQ(f.mission.goals[1].position.y, 40.0);
  EXPECT_EQ(f.mission.goals[2].capability, "");
  EXPECT_EQ(f.mission.goals[0].type, "take-image");
  EXPECT_DOUBLE_EQ(f.config.gamma, 0.3);
  EXPECT_EQ(f.config.k, 2);
  EXPECT_EQ(f.config.seed, 7u);
  EXPECT_FALSE(f.config.improve);
  EXPECT_DOUBLE_EQ(f.config.improve_time_budget_s, 0.5);
  EXPECT_FALSE(f.has_travel);
  const TravelTimeFn t = makeTravelTime(f);
  EXPECT_DOUBLE_EQ(t(0, {Location::Kind::kStart, 0}, {Location::Kind::kGoal, 1}), 50.0 / 2.0);

  Allocation a;
  ASSERT_TRUE(allocate(f.mission, f.config, t, &a).ok);
  const std::string json = allocationToJson(f.mission, a, 0.25);
  for (const char* key : {"\"robots\": [{\"name\": \"auv1\"", "\"goal_region\": {\"img_poi1\": ", "\"regions\": [[",
                          "\"weights\": [[", "\"unallocated\": []", "\"estimated_makespan_before_improvement\": ",
                          "\"estimated_makespan\": ", "\"allocation_s\": 0.25}", "\"first_goal\": ", "\"travel\": "})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  EXPECT_EQ(json.find('\n'), std::string::npos);
  const std::string table = allocationTable(f.mission, a);
  EXPECT_NE(table.find("robot"), std::string::npos);
  EXPECT_NE(table.find("est. makespan"), std::string::npos);
  EXPECT_NE(table.find("unallocated goals: none"), std::string::npos);
}

TEST(MissionIo, JsonIsAcceptedToo)
{
  const std::string json =
      R"({"robots": [{"name": "auv1", "capabilities": ["a"], "start": [0.0, 0.0, 0.0], "speed": 1.5}],)"
      R"( "goals": [{"name": "g1", "type": "t", "waypoint": "w1", "position": [3.0, 4.0, 0.0],)"
      R"( "capability": "", "duration": 10.0}], "settings": {"gamma": 0.45, "improve": true}})";
  MissionFile f;
  const Status s = parseMissionYaml(json, "m.json", &f);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(f.mission.goals[0].capability, "");
  EXPECT_DOUBLE_EQ(makeTravelTime(f)(0, {Location::Kind::kStart, 0}, {Location::Kind::kGoal, 0}), 5.0 / 1.5);
  EXPECT_EQ(errorOf(R"({"robots": [{"name": "auv1", "capabilities": ["a"], "start": [0, 0, 0]}],)"
                    "\n"
                    R"( "goals": [{"name": "g1", "position": [1, 1, 1], "duration": -1}]})"),
            "m.yaml:2: goals[0].duration: must be >= 0");
}

TEST(MissionIo, TravelMatrix)
{
  const std::string text = std::string(kGood) + R"(travel:
  waypoints: [dock, poi1, poi2]
  distance: [[0, 10, 20], [10, 0, null], [20, -1, 0]]
  durations: {auv2: [[0, 7, 8], [7, 0, 9], [8, 9, 0]]}
)";
  MissionFile f;
  const Status s = parseMissionYaml(text, "m.yaml", &f);
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_TRUE(f.has_travel);
  const TravelTimeFn t = makeTravelTime(f);
  const Location g0{Location::Kind::kGoal, 0}, g1{Location::Kind::kGoal, 1}, g2{Location::Kind::kGoal, 2};
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(t(0, g0, g1), inf);              // poi1 -> poi2: null = unreachable
  EXPECT_DOUBLE_EQ(t(0, g1, g0), inf);              // negative = unreachable
  EXPECT_DOUBLE_EQ(t(0, g0, g2), 0.0);              // same waypoint
  EXPECT_DOUBLE_EQ(t(1, g0, g1), 9.0);              // per-robot durations override
  EXPECT_DOUBLE_EQ(t(1, {Location::Kind::kStart, 1}, g1), 8.0);  // start_waypoint dock
  // auv1 has only a start position: Euclidean from it to (100, 0, -10) / 2.
  EXPECT_DOUBLE_EQ(t(0, {Location::Kind::kStart, 0}, g0), std::sqrt(100.0 * 100.0 + 100.0) / 2.0);
}

TEST(MissionIo, ErrorsNameFileLineAndField)
{
  EXPECT_EQ(errorOf(edit("duration: 25", "duration: -3")), "m.yaml:19: goals[1].duration: must be >= 0");
  EXPECT_EQ(errorOf(edit("position: [30, 40, 0]", "position: [.nan, 40, 0]")), "m.yaml:17: goals[1].position.x: is NaN");
  EXPECT_EQ(errorOf(edit("start: [0, 0, 0]", "start: [0, .inf, 0]")), "m.yaml:4: robots[0].start.y: is infinite");
  EXPECT_EQ(errorOf(edit("speed: 2.0", "speed: 0")), "m.yaml:5: robots[0].speed: must be > 0");
  EXPECT_EQ(errorOf(edit("speed: 2.0", "speed: fast")), "m.yaml:5: robots[0].speed: must be a number, got 'fast'");
  EXPECT_EQ(errorOf(edit("name: auv2", "name: auv1")), "m.yaml:6: robots[1].name: duplicate robot name 'auv1'");
  EXPECT_EQ(errorOf(edit("name: valve_poi2", "name: img_poi1")),
            "m.yaml:15: goals[1].name: duplicate goal name 'img_poi1'");
  EXPECT_EQ(errorOf(edit("capabilities: [inspect-valve]", "capabilities: []")),
            "m.yaml:7: robots[1].capabilities: is empty (robot 'auv2' has no capabilities)");
  EXPECT_EQ(errorOf(edit("gamma: 0.3", "gamma: 1.5")), "m.yaml:22: settings.gamma: must be in [0, 1]");
  EXPECT_EQ(errorOf(edit("k: 2", "k: -1")), "m.yaml:22: settings.k: must be >= 0 (0 = number of robots)");
  EXPECT_EQ(errorOf(edit("improve: false", "improve: maybe")),
            "m.yaml:22: settings.improve: must be true or false, got 'maybe'");
  EXPECT_EQ(errorOf(edit("    duration: 10\n", "")),
            "m.yaml:10: goals[0].duration: missing (execution time of the task, s)");
  EXPECT_EQ(errorOf(edit("start_waypoint: dock", "start_waypoint: nowhere")),
            "m.yaml:8: robots[1].start_waypoint: 'nowhere' is not in waypoints (and no start given)");
  EXPECT_EQ(errorOf(edit("waypoint: poi1\n    capability", "waypoint: poi9\n    capability")),
            "m.yaml:10: goals[0].position: missing (give position: [x, y, z] or a waypoint listed in waypoints, "
            "'poi9' is not)");
  EXPECT_EQ(errorOf(edit("goals:", "goalz:")), "m.yaml:1: goals: must be a non-empty list of goals");
  EXPECT_EQ(errorOf("robots: [\n  {name: a"), errorOf("robots: [\n  {name: a"));  // deterministic
  EXPECT_EQ(errorOf("robots: [\n  {name: a").rfind("m.yaml:", 0), 0u);
  EXPECT_NE(errorOf("robots: [\n  {name: a").find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(errorOf(std::string(kGood) + "travel: {waypoints: [dock, poi1], distance: [[0, 1], [1, 0]]}\n"),
            "m.yaml:15: goals[1].waypoint: 'poi2' is not in travel.waypoints");
  EXPECT_EQ(errorOf(std::string(kGood) + "travel: {waypoints: [dock, poi1, poi2], distance: [[0, 1], [1, 0]]}\n"),
            "m.yaml:23: travel.distance: must be a list of 3 rows (one per travel waypoint)");
  EXPECT_EQ(errorOf(std::string(kGood) +
                    "travel: {waypoints: [dock, poi1, poi2], distance: [[0,1,1],[1,0,1],[1,1,0]], "
                    "durations: {auv9: []}}\n"),
            "m.yaml:23: travel.durations.auv9: no robot named 'auv9'");
  MissionFile f;
  const Status s = loadMissionFile("/nonexistent/mission.yaml", &f);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.message, "/nonexistent/mission.yaml: cannot read the mission file");
}

TEST(MissionIo, EnergyAndRechargePoints)
{
  const std::string text = edit("    speed: 2.0\n", "    speed: 2.0\n    energy: {capacity: 500, initial: 400, per_metre: 1.5, per_action_second: 0.5}\n") +
                           "recharge_points:\n  - {name: d1, waypoint: dock, rate: 5}\n  - {position: [1, 2, 3], rate: 2}\n";
  MissionFile f;
  const Status s = parseMissionYaml(text, "m.yaml", &f);
  ASSERT_TRUE(s.ok) << s.message;
  const EnergyModel& e = f.mission.robots[0].energy;
  EXPECT_TRUE(e.enabled());
  EXPECT_EQ(e.capacity, 500.0);
  EXPECT_EQ(e.initial, 400.0);
  EXPECT_EQ(e.per_metre, 1.5);
  EXPECT_EQ(e.per_action_second, 0.5);
  EXPECT_FALSE(f.mission.robots[1].energy.enabled());
  ASSERT_EQ(f.mission.recharge_points.size(), 2u);
  EXPECT_EQ(f.mission.recharge_points[0].position.y, 50.0);
  EXPECT_EQ(f.mission.recharge_points[1].rate, 2.0);
  Allocation a;
  ASSERT_TRUE(allocate(f.mission, f.config, makeTravelTime(f), &a).ok);
  EXPECT_NE(allocationToJson(f.mission, a, 0).find("\"energy_feasible\": true"), std::string::npos);

  EXPECT_EQ(errorOf(edit("    speed: 2.0\n", "    speed: 2.0\n    energy: {capacity: 10, initial: 11}\n")),
            "m.yaml:6: robots[0].energy.initial: must be in [0, capacity]");
  EXPECT_EQ(errorOf(std::string(kGood) + "recharge_points: [{position: [0, 0, 0], rate: 0}]\n"),
            "m.yaml:23: recharge_points[0].rate: must be > 0");
}

TEST(MissionIo, JsonHelpers)
{
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(jsonNumber(std::nan("")), "null");
  EXPECT_EQ(jsonNumber(123.4), "123.4");
  EXPECT_EQ(jsonNumber(0.1 + 0.2), "0.30000000000000004");  // round-trips
  EXPECT_EQ(jsonString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
}

TEST(MissionIo, Experiment1AllocatesEveryGoal)
{
  MissionFile f;
  const Status s = loadMissionFile(std::string(DHRTA_CONFIG_DIR) + "/experiment1.yaml", &f);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(f.mission.robots.size(), 4u);
  EXPECT_EQ(f.mission.goals.size(), 17u);
  Allocation a;
  ASSERT_TRUE(allocate(f.mission, f.config, makeTravelTime(f), &a).ok);
  EXPECT_TRUE(a.unallocated.empty());
  std::size_t n = 0;
  for (std::size_t r = 0; r < a.robots.size(); ++r)
  {
    n += a.robots[r].goals.size();
    for (std::size_t g : a.robots[r].goals)
      EXPECT_TRUE(capable(f.mission.robots[r], f.mission.goals[g]));
  }
  EXPECT_EQ(n, 17u);
  EXPECT_LE(a.makespan, a.makespan_before_improvement);
}

namespace
{
/// Run the dhrta_allocate binary (argv list, no shell); returns its exit
/// status and fills stdout / stderr.
int runCli(const std::vector<std::string>& args, std::string* out, std::string* err)
{
  int po[2], pe[2];
  if (pipe(po) != 0 || pipe(pe) != 0)
    return -1;
  const pid_t pid = fork();
  if (pid == 0)
  {
    dup2(po[1], 1);
    dup2(pe[1], 2);
    close(po[0]);
    close(pe[0]);
    std::vector<char*> argv;
    static std::string bin = DHRTA_ALLOCATE_BIN;
    argv.push_back(&bin[0]);
    std::vector<std::string> copy = args;
    for (std::string& a : copy)
      argv.push_back(&a[0]);
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  close(po[1]);
  close(pe[1]);
  auto drain = [](int fd, std::string* s) {
    char buf[4096];
    ssize_t n;
    while ((n = read(fd, buf, sizeof(buf))) > 0)
      s->append(buf, static_cast<std::size_t>(n));
    close(fd);
  };
  drain(po[0], out);  // outputs here are small: reading one pipe then the other is safe
  drain(pe[0], err);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(Cli, JsonIsTheLastLineAndBadInputExitsTwo)
{
  const std::string dir = testing::TempDir();
  const std::string good = dir + "/dhrta_cli_good.yaml", bad = dir + "/dhrta_cli_bad.yaml",
                    out_dir = dir + "/dhrta_cli_out", old_json = dir + "/dhrta_cli_old.json";
  std::ofstream(good) << kGood;
  std::ofstream(bad) << edit("duration: 25", "duration: -3");
  std::string out, err;
  EXPECT_EQ(runCli({"--mission", good, "--table", "--json", "--out", out_dir, "--gamma", "0.5", "--no-improve"},
                   &out, &err),
            0)
      << err;
  ASSERT_FALSE(out.empty());
  ASSERT_EQ(out.back(), '\n');
  const std::string last = out.substr(out.rfind('\n', out.size() - 2) + 1);
  EXPECT_EQ(last.rfind("{\"robots\": [", 0), 0u) << last;
  EXPECT_NE(last.find("\"improvement\": {\"ran\": false"), std::string::npos);
  EXPECT_NE(last.find("\"settings\": {\"gamma\": 0.5, \"k\": 2, \"regions\": 2, \"seed\": 7, \"improve\": false"),
            std::string::npos)
      << last;
  EXPECT_NE(out.find("est. makespan"), std::string::npos);  // the table came first
  std::ifstream written(out_dir + "/allocation.json");  // --out is a folder
  std::string file_json;
  std::getline(written, file_json);
  EXPECT_EQ(file_json + "\n", last);

  // the old --out FILE.json still writes that file, and says it is deprecated
  out.clear();
  err.clear();
  EXPECT_EQ(runCli({"--mission", good, "--out", old_json, "--gamma", "0.5", "--no-improve"}, &out, &err), 0);
  EXPECT_NE(err.find("--out FILE.json is deprecated"), std::string::npos) << err;
  std::ifstream old_written(old_json);
  std::string old_file;
  std::getline(old_written, old_file);
  EXPECT_EQ(old_file.rfind("{\"robots\": [", 0), 0u) << old_file;

  out.clear();
  err.clear();
  EXPECT_EQ(runCli({"--mission", bad, "--json"}, &out, &err), 2);
  EXPECT_EQ(err, bad + ":19: goals[1].duration: must be >= 0\n");
  EXPECT_TRUE(out.empty());
  err.clear();
  EXPECT_EQ(runCli({"--mission", good, "--gamma", "7"}, &out, &err), 2);
  EXPECT_NE(err.find("--gamma"), std::string::npos);
  err.clear();
  EXPECT_EQ(runCli({"--mission", dir + "/does_not_exist.yaml"}, &out, &err), 2);
  EXPECT_NE(err.find("cannot read the mission file"), std::string::npos);
  std::remove(good.c_str());
  std::remove(bad.c_str());
  std::remove(old_json.c_str());
  std::remove((out_dir + "/allocation.json").c_str());
  std::remove(out_dir.c_str());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
