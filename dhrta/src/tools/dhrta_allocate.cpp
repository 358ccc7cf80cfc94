/// \file dhrta_allocate.cpp
/// \brief CLI over the DHRTA allocation core (Carreno et al., ICAPS 2020):
/// read a mission file, run RD + GA (+ improvement), print a table and/or JSON.

#include "dhrta/allocation.h"
#include "dhrta/mission_io.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace
{
const char* kUsage =
    "usage: dhrta_allocate --mission FILE [--gamma G] [--k K] [--seed S] [--no-improve]\n"
    "                      [--improve-budget SECONDS] [--improve-iterations N] [--improve-kicks N]\n"
    "                      [--table] [--json] [--out DIR] [--version] [-h]\n"
    "\n"
    "Allocates the goals of a mission (YAML or JSON) to its robots with DHRTA\n"
    "(Carreno et al., ICAPS 2020): k-means Robot Distribution, Goal Allocation\n"
    "(cost = gamma (M_r + duration) + (1 - gamma) travel), then a deterministic\n"
    "improvement of the estimated mission makespan (unless --no-improve).\n"
    "\n"
    "  --mission FILE          mission file (robots, goals, waypoints, travel, settings)\n"
    "  --gamma G               Eq. 5 weight in [0, 1] (default: settings.gamma, else the core's)\n"
    "  --k K                   number of regions, 0 = number of robots (default 0)\n"
    "  --seed S                k-means++ seed (default 1)\n"
    "  --no-improve            skip the improvement phase\n"
    "  --improve-budget S      improvement wall-clock budget, s (default 0.5)\n"
    "  --improve-iterations N  cap on accepted improvement moves (default 1000)\n"
    "  --improve-kicks N       iterated local search: stop after N kicks in a row without\n"
    "                          improvement (default 60; 0 = descent only)\n"
    "  --table                 print a readable table (default when neither --json nor --out)\n"
    "  --json                  print the result as one JSON object, the last line of stdout\n"
    "  --out DIR               output folder (created): DIR/allocation.json, the JSON result\n"
    "  --version               print the version and exit\n"
    "\n"
    "With a travel matrix in the file, a robot that has a start position but no\n"
    "start_waypoint travels Euclidean (distance / speed) to its first goal.\n"
    "Flags override the file's settings.\n"
    "\n"
    "exit status:\n"
    "  0   allocated, also when some goals are unallocated (they are listed with a reason)\n"
    "  1   --out cannot be written\n"
    "  2   bad usage or bad input (the message names the file, line and field)\n";

int usageError(const std::string& msg)
{
  std::cerr << "dhrta_allocate: " << msg << " (see dhrta_allocate --help)\n";
  return 2;
}

bool parseDouble(const std::string& s, double* v)
{
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0';
}

bool parseLong(const std::string& s, long* v)
{
  char* end = nullptr;
  *v = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && end && *end == '\0';
}
}  // namespace

int main(int argc, char** argv)
{
  std::string mission_path, out_path;
  bool table = false, json = false;
  bool set_gamma = false, set_k = false, set_seed = false, no_improve = false, set_budget = false, set_iter = false, set_kicks = false;
  double gamma = 0.0, budget = 0.0;
  long k = 0, seed = 0, iterations = 0, kicks = 0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc)
        return false;
      *v = argv[++i];
      return true;
    };
    std::string v;
    if (a == "-h" || a == "--help")
    {
      std::cout << kUsage;
      return 0;
    }
    else if (a == "--mission")
    {
      if (!value(&mission_path))
        return usageError("--mission needs a file");
    }
    else if (a == "--version")
    {
      std::cout << "dhrta_allocate " << DHRTA_VERSION << "\n";
      return 0;
    }
    else if (a == "--out")
    {
      if (!value(&out_path))
        return usageError("--out needs a folder");
    }
    else if (a == "--gamma")
    {
      if (!value(&v) || !parseDouble(v, &gamma) || !(gamma >= 0.0 && gamma <= 1.0))
        return usageError("--gamma needs a number in [0, 1]");
      set_gamma = true;
    }
    else if (a == "--k")
    {
      if (!value(&v) || !parseLong(v, &k) || k < 0 || k > 1000000)
        return usageError("--k needs an integer >= 0 (0 = number of robots)");
      set_k = true;
    }
    else if (a == "--seed")
    {
      if (!value(&v) || !parseLong(v, &seed) || seed < 0 || seed > 4294967295L)
        return usageError("--seed needs an integer in [0, 2^32)");
      set_seed = true;
    }
    else if (a == "--improve-budget")
    {
      if (!value(&v) || !parseDouble(v, &budget) || !(budget >= 0.0) || budget > 1e6)
        return usageError("--improve-budget needs a number of seconds >= 0");
      set_budget = true;
    }
    else if (a == "--improve-iterations")
    {
      if (!value(&v) || !parseLong(v, &iterations) || iterations < 0 || iterations > 100000000)
        return usageError("--improve-iterations needs an integer >= 0");
      set_iter = true;
    }
    else if (a == "--improve-kicks")
    {
      if (!value(&v) || !parseLong(v, &kicks) || kicks < 0 || kicks > 100000000)
        return usageError("--improve-kicks needs an integer >= 0");
      set_kicks = true;
    }
    else if (a == "--no-improve")
      no_improve = true;
    else if (a == "--table")
      table = true;
    else if (a == "--json")
      json = true;
    else
      return usageError("unknown argument '" + a + "'");
  }
  if (mission_path.empty())
    return usageError("--mission FILE is required");
  if (!json && out_path.empty())
    table = true;

  dhrta::MissionFile file;
  dhrta::Status st = dhrta::loadMissionFile(mission_path, &file);
  if (!st.ok)
  {
    std::cerr << st.message << "\n";
    return 2;
  }
  dhrta::AllocationConfig& cfg = file.config;
  if (set_gamma)
    cfg.gamma = gamma;
  if (set_k)
    cfg.k = static_cast<int>(k);
  if (set_seed)
    cfg.seed = static_cast<unsigned>(seed);
  if (no_improve)
    cfg.improve = false;
  if (set_budget)
    cfg.improve_time_budget_s = budget;
  if (set_iter)
    cfg.improve_max_iterations = static_cast<int>(iterations);
  if (set_kicks)
    cfg.improve_kicks = static_cast<int>(kicks);

  const dhrta::TravelTimeFn travel = dhrta::makeTravelTime(file);
  dhrta::Allocation alloc;
  const auto t0 = std::chrono::steady_clock::now();
  st = dhrta::allocate(file.mission, cfg, travel, &alloc);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!st.ok)
  {
    std::cerr << mission_path << ": " << st.message << "\n";
    return 2;
  }
  const std::string out_json = dhrta::allocationToJson(file.mission, alloc, seconds, &cfg);
  if (!out_path.empty())
  {
    std::error_code ec;
    if (out_path.size() > 5 && out_path.compare(out_path.size() - 5, 5, ".json") == 0 &&
        !std::filesystem::is_directory(out_path, ec))
      // the old --out FILE.json, kept for the scripts of earlier measurements
      std::cerr << "dhrta_allocate: --out FILE.json is deprecated, --out is a folder (DIR/allocation.json)\n";
    else
    {
      std::filesystem::create_directories(out_path, ec);
      if (ec)
      {
        std::cerr << "dhrta_allocate: cannot create " << out_path << ": " << ec.message() << "\n";
        return 1;
      }
      out_path += "/allocation.json";
    }
    const std::string tmp = out_path + ".tmp";
    {
      std::ofstream out(tmp);
      out << out_json << "\n";
      if (!out)
      {
        std::cerr << "dhrta_allocate: cannot write " << tmp << "\n";
        return 1;
      }
    }
    if (std::rename(tmp.c_str(), out_path.c_str()) != 0)
    {
      std::cerr << "dhrta_allocate: cannot rename " << tmp << " to " << out_path << "\n";
      return 1;
    }
  }
  if (table)
    std::cout << dhrta::allocationTable(file.mission, alloc) << std::flush;
  if (json)
    std::cout << out_json << std::endl;
  return 0;
}
