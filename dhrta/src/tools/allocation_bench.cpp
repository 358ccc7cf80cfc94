/// \file allocation_bench.cpp
/// \brief Benchmark of RD + GA (Carreno et al., ICAPS 2020) on seeded random
/// heterogeneous missions: incremental GA vs the naive O(G^2 R) GA, plus the
/// improvement phase timed separately.  Last stdout line: one JSON object.

#include "dhrta/allocation.h"
#include "dhrta/random_mission.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

const char* kUsage =
    "usage: allocation_bench --goals G --robots R [--seed S] [--clusters C]\n"
    "                        [--improve-budget SECONDS] [--improve-iterations N] [--json]\n"
    "                        [--version] [-h]\n"
    "\n"
    "Times RD+GA (improvement off) on a seeded random mission (Table 1 fleet,\n"
    "clustered goals; median and min of >= 3 runs), the naive\n"
    "O(G^2 R) GA for G <= 2000 (must give the same allocation), then the\n"
    "improvement phase separately.\n"
    "\n"
    "  --goals G               goals of the random mission\n"
    "  --robots R              robots of the random mission\n"
    "  --seed S                mission seed (default 1)\n"
    "  --clusters C            goal clusters, 0 = one per robot (default 0)\n"
    "  --improve-budget S      wall-clock budget of the improvement phase, s (default 1)\n"
    "  --improve-iterations N  cap on accepted improvement moves (default: the core's)\n"
    "  --json                  stdout is only the JSON summary (the readable lines go to\n"
    "                          stderr); without it the readable lines, then the JSON\n"
    "                          summary as the last line\n"
    "  --version               print the version and exit\n"
    "\n"
    "exit status:\n"
    "  0   timed; the naive and incremental GA agree\n"
    "  1   the naive and incremental GA disagree\n"
    "  2   bad usage\n";

/// Median wall time of fn() over adaptive repetitions (>= 3 runs, up to
/// `max_runs`, stopping once `total_s` has been spent): one slow sample on a
/// shared machine does not decide the figure.
double medianSeconds(const std::function<void()>& fn, int max_runs = 200, double total_s = 0.3,
                     double* min_out = nullptr)
{
  const int min_runs = std::min(3, max_runs);
  std::vector<double> t;
  const auto start = Clock::now();
  do
  {
    const auto t0 = Clock::now();
    fn();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  } while (static_cast<int>(t.size()) < min_runs ||
           (static_cast<int>(t.size()) < max_runs &&
            std::chrono::duration<double>(Clock::now() - start).count() < total_s));
  std::sort(t.begin(), t.end());
  if (min_out)
    *min_out = t.front();
  return t[t.size() / 2];
}

bool sameAllocation(const std::vector<dhrta::RobotAllocation>& a, const std::vector<dhrta::Unallocated>& ua,
                    const std::vector<dhrta::RobotAllocation>& b, const std::vector<dhrta::Unallocated>& ub)
{
  if (a.size() != b.size() || ua.size() != ub.size())
    return false;
  for (std::size_t r = 0; r < a.size(); ++r)
    if (a[r].goals != b[r].goals || a[r].makespan != b[r].makespan)
      return false;
  for (std::size_t i = 0; i < ua.size(); ++i)
    if (ua[i].goal != ub[i].goal || ua[i].reason != ub[i].reason)
      return false;
  return true;
}

double maxMakespan(const std::vector<dhrta::RobotAllocation>& s)
{
  double m = 0.0;
  for (const auto& r : s)
    m = std::max(m, r.makespan);
  return m;
}
}  // namespace

int main(int argc, char** argv)
{
  long goals = -1, robots = -1, seed = 1, clusters = 0, iterations = -1;
  double budget = 1.0;
  bool json = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
    {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--version")
    {
      std::cout << "allocation_bench " << DHRTA_VERSION << "\n";
      return 0;
    }
    if (a == "--json")
    {
      json = true;
      continue;
    }
    if (i + 1 >= argc)
    {
      std::cerr << "allocation_bench: " << a << " needs a value (or is unknown)\n" << kUsage;
      return 2;
    }
    char* end = nullptr;
    const std::string v = argv[++i];
    if (a == "--improve-budget")
      budget = std::strtod(v.c_str(), &end);
    else
    {
      const long n = std::strtol(v.c_str(), &end, 10);
      if (a == "--goals")
        goals = n;
      else if (a == "--robots")
        robots = n;
      else if (a == "--seed")
        seed = n;
      else if (a == "--clusters")
        clusters = n;
      else if (a == "--improve-iterations")
        iterations = n;
      else
      {
        std::cerr << "allocation_bench: unknown argument '" << a << "'\n" << kUsage;
        return 2;
      }
    }
    if (v.empty() || *end != '\0')
    {
      std::cerr << "allocation_bench: " << a << ": not a number: '" << v << "'\n";
      return 2;
    }
  }
  if (goals < 1 || robots < 1 || goals > 1000000 || robots > 100000 || seed < 0 || !(budget >= 0.0))
  {
    std::cerr << "allocation_bench: --goals and --robots must be >= 1\n" << kUsage;
    return 2;
  }

  const dhrta::Mission mission =
      dhrta::randomMission(static_cast<int>(goals), static_cast<int>(robots), static_cast<unsigned>(seed),
                           static_cast<int>(clusters));
  dhrta::AllocationConfig cfg;
  cfg.seed = static_cast<unsigned>(seed);
  cfg.improve = false;
  cfg.improve_time_budget_s = budget;
  if (iterations >= 0)
    cfg.improve_max_iterations = static_cast<int>(iterations);
  const dhrta::TravelTimeFn travel = dhrta::euclideanTravelTime(mission);

  dhrta::Allocation alloc;
  dhrta::Status st;
  double allocation_min_s = 0.0;
  const double allocation_s =
      medianSeconds([&] { st = dhrta::allocate(mission, cfg, travel, &alloc); }, 200, 0.3, &allocation_min_s);
  if (!st.ok)
  {
    std::cerr << "allocation_bench: " << st.message << "\n";
    return 2;
  }
  dhrta::Distribution dist;
  const double rd_s = medianSeconds([&] { dhrta::robotsDistribution(mission, cfg, travel, &dist); });
  const std::vector<dhrta::RobotAllocation> init = dhrta::initialState(mission, travel, dist);
  std::vector<dhrta::RobotAllocation> inc;
  std::vector<dhrta::Unallocated> inc_un;
  const double ga_s = medianSeconds([&] {
    inc = init;
    dhrta::goalAllocation(mission, cfg, travel, &inc, &inc_un);
  });

  const bool run_naive = goals <= 2000;
  double naive_s = -1.0;
  bool same = true;
  if (run_naive)
  {
    std::vector<dhrta::RobotAllocation> nv;
    std::vector<dhrta::Unallocated> nv_un;
    naive_s = medianSeconds([&] {
      nv = init;
      dhrta::goalAllocationNaive(mission, cfg, travel, &nv, &nv_un);
    }, 20, 0.5);
    same = sameAllocation(inc, inc_un, nv, nv_un) && sameAllocation(alloc.robots, alloc.unallocated, nv, nv_un);
  }

  std::vector<dhrta::RobotAllocation> improved = alloc.robots;
  dhrta::ImprovementStats im;
  dhrta::improveAllocation(mission, cfg, travel, &improved, &im);

  std::ostream& human = json ? std::cerr : std::cout;  // --json: only the JSON line on stdout
  human << "mission: " << goals << " goals, " << robots << " robots, seed " << seed << "\n"
            << "RD+GA (allocate, improvement off): " << allocation_s * 1e3 << " ms median, "
            << allocation_min_s * 1e3 << " ms min  (RD " << rd_s * 1e3
            << " ms, incremental GA " << ga_s * 1e3 << " ms)\n";
  if (run_naive)
    human << "naive O(G^2 R) GA: " << naive_s * 1e3 << " ms, same allocation: " << (same ? "yes" : "NO") << "\n";
  human << "estimated makespan " << maxMakespan(alloc.robots) << " s; after improvement " << im.makespan_after
            << " s (" << im.iterations << " moves, " << im.seconds * 1e3 << " ms, "
            << (im.local_optimum ? "local optimum" : im.budget_exhausted ? "time budget reached" : "iteration cap")
            << ")\n";
  std::cout << "{\"goals\": " << goals << ", \"robots\": " << robots << ", \"seed\": " << seed
            << ", \"allocation_s\": " << allocation_s << ", \"allocation_min_s\": " << allocation_min_s
            << ", \"rd_s\": " << rd_s << ", \"ga_s\": " << ga_s;
  if (run_naive)
    std::cout << ", \"naive_s\": " << naive_s << ", \"same_allocation\": " << (same ? "true" : "false");
  std::cout << ", \"unallocated\": " << alloc.unallocated.size()
            << ", \"estimated_makespan\": " << maxMakespan(alloc.robots)
            << ", \"improve_s\": " << im.seconds << ", \"improve_iterations\": " << im.iterations
            << ", \"improve_local_optimum\": " << (im.local_optimum ? "true" : "false")
            << ", \"estimated_makespan_improved\": " << im.makespan_after << "}" << std::endl;
  return same ? 0 : 1;
}
