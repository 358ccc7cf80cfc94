/// \file improve.cpp
/// \brief Improvement phase (ours, beyond Carreno et al., ICAPS 2020): a
/// deterministic local search over the GA result against the estimated
/// mission makespan (max over robots of travel + execution time).

#include "dhrta/improve.h"
#include "dhrta/energy.h"
#include "dhrta/route.h"
#include "allocation_internal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numeric>
#include <random>

namespace dhrta
{
namespace
{
const double kInf = std::numeric_limits<double>::infinity();
constexpr long kStartNode = -1;
constexpr std::size_t kMaxCache = std::size_t(1) << 21;  // 16 MB of memoised travel times
constexpr std::size_t kMaxSegment = 3;                   // goals moved together between robots
// Work cap of the iterated local search, in candidates tried plus goals of
// exact route evaluations (about 0.06 s on an idle core for a 90-goal,
// 5-robot low-energy problem): bounds its time deterministically, so the
// time budget stays a safety net.
constexpr unsigned long kMaxKickWork = 2000000UL;
// The budget is CPU time; the wall clock stops the phase at this many times the
// budget plus this many seconds (a process the machine starves of CPU still ends).
constexpr double kWallFactor = 4.0;
constexpr double kWallExtraS = 5.0;

class Improver
{
public:
  Improver(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
           std::vector<std::vector<std::size_t>> routes)
    : mission_(mission)
    , config_(config)
    , travel_(travel)
    , cap_(mission)
    , routes_(std::move(routes))
    , mk_(routes_.size())
    , cpu0_(std::clock())
    , cpu_budget_(config.improve_time_budget_s * CLOCKS_PER_SEC)
    , deadline_(std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(kWallFactor * config.improve_time_budget_s + kWallExtraS)))
  {
    const std::size_t ng = mission_.goals.size(), entries = routes_.size() * (ng + 1) * ng;
    if (entries <= kMaxCache)
      cache_.assign(entries, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t r = 0; r < mission_.robots.size(); ++r)
      energy_ = energy_ || detours(r);
    pl_.resize(routes_.size());
    fin_.assign(routes_.size(), 0);
    for (std::size_t r = 0; r < routes_.size(); ++r)
    {
      mk_[r] = eval(r, routes_[r]);
      pl_[r] = plain(r, routes_[r]);
      refreshFinal(r);
    }
  }

  double maxMakespan() const { return mk_.empty() ? 0.0 : *std::max_element(mk_.begin(), mk_.end()); }
  double sumMakespan() const { return std::accumulate(mk_.begin(), mk_.end(), 0.0); }
  const std::vector<std::vector<std::size_t>>& routes() const { return routes_; }

  /// First-improvement local search.  Source robots are visited cyclically,
  /// starting with the largest makespan and continuing after the robot of the
  /// last accepted move (re-scanning a failed prefix after every move would
  /// cost a full pass); on each robot the neighbourhoods are tried in order:
  /// relocate a segment, swap, tail exchange, or-opt, 2-opt.  Stops when a whole cycle finds
  /// nothing (local optimum), at the iteration cap or at the time budget.
  void descend(ImprovementStats* stats)
  {
    const std::size_t nr = routes_.size();
    prepareScan();
    std::size_t cursor = order_.empty() ? 0 : order_[0];
    std::size_t failed = 0;  // consecutive source robots without a move
    while (stats->iterations < config_.improve_max_iterations && failed < nr && !out_of_time_)
    {
      const std::size_t a = cursor;
      int kind = 0;
      if (relocateBetween(a))
        kind = 1;
      else if (!out_of_time_ && swapBetween(a))
        kind = 2;
      else if (!out_of_time_ && exchangeTails(a))
        kind = 2;
      else if (!out_of_time_ && moveWithin(a))
        kind = 1;
      else if (!out_of_time_ && reverseWithin(a))
        kind = 3;
      if (kind == 0)
      {
        if (!out_of_time_)
        {
          ++failed;
          cursor = (cursor + 1) % nr;
        }
        continue;
      }
      failed = 0;  // stay on robot a: it may have more
      ++stats->iterations;
      if (kind == 1)
        ++stats->relocations;
      else if (kind == 2)
        ++stats->swaps;
      else
        ++stats->reversals;
      prepareScan();
    }
    stats->local_optimum = failed >= nr && !out_of_time_;
    stats->budget_exhausted = out_of_time_;
  }

  /// Descent, then iterated local search: from the best allocation found, a
  /// kick (two goals moved to other capable robots at their cheapest
  /// insertion, one of them off the critical robot, whatever that costs),
  /// then a descent; the result replaces the best when its key (infeasible
  /// robots, max, sum) is better.  Stops after config.improve_kicks kicks
  /// in a row that improve nothing, or when the work cap kMaxKickWork (on
  /// top of the first descent's) is spent.  The kicks draw from a std::mt19937
  /// seeded with config.seed: deterministic for a given input.
  void run(ImprovementStats* stats)
  {
    descend(stats);
    if (config_.improve_kicks <= 0 || config_.improve_max_iterations <= 0 || out_of_time_ || routes_.size() < 2)
      return;
    std::mt19937 rng(config_.seed);
    auto best_routes = routes_;
    auto best_mk = mk_, best_pl = pl_;
    int best_inf = 0;
    double best_max = 0.0, best_sum = 0.0;
    keyOf(mk_, &best_inf, &best_max, &best_sum);
    int idle = 0;
    const unsigned long work0 = work_;
    while (idle < config_.improve_kicks && work_ - work0 < kMaxKickWork && !out_of_time_)
    {
      if (!kick(rng))
        break;
      ++stats->kicks;
      ImprovementStats inner;
      descend(&inner);
      int inf = 0;
      double mx = 0.0, sum = 0.0;
      keyOf(mk_, &inf, &mx, &sum);
      const double eps = 1e-9 * (1.0 + best_max);
      if (inf < best_inf || (inf == best_inf && (mx < best_max - eps || (mx <= best_max && sum < best_sum - eps))))
      {
        best_routes = routes_;
        best_mk = mk_;
        best_pl = pl_;
        best_inf = inf;
        best_max = mx;
        best_sum = sum;
        ++stats->kicks_improved;
        stats->iterations += inner.iterations;
        stats->relocations += inner.relocations;
        stats->swaps += inner.swaps;
        stats->reversals += inner.reversals;
        idle = 0;
      }
      else
      {
        routes_ = best_routes;
        mk_ = best_mk;
        pl_ = best_pl;
        for (std::size_t r = 0; r < routes_.size(); ++r)
          refreshFinal(r);
        ++idle;
      }
    }
    routes_ = std::move(best_routes);
    mk_ = std::move(best_mk);
    pl_ = std::move(best_pl);
    stats->budget_exhausted = out_of_time_;
  }

private:
  /// Move goal `pos` of robot `a` to a random capable robot other than a, at
  /// the position of least added plain makespan; false when it has none.
  bool kickGoal(std::mt19937& rng, std::size_t a, std::size_t pos)
  {
    const std::size_t g = routes_[a][pos];
    std::vector<std::size_t> cands;
    for (std::size_t b = 0; b < routes_.size(); ++b)
      if (b != a && cap_.can(g, b))
        cands.push_back(b);
    if (cands.empty())
      return false;
    const std::size_t b = cands[rng() % cands.size()];
    std::vector<std::size_t>& rb = routes_[b];
    std::size_t best_j = rb.size();
    double best = kInf;
    for (std::size_t j = 0; j <= rb.size(); ++j)
    {
      const long p = j == 0 ? kStartNode : static_cast<long>(rb[j - 1]);
      double ins = T(b, p, g);
      if (j < rb.size())
        ins += T(b, g, rb[j]) - T(b, p, rb[j]);
      if (ins < best)
      {
        best = ins;
        best_j = j;
      }
    }
    routes_[a].erase(routes_[a].begin() + static_cast<std::ptrdiff_t>(pos));
    rb.insert(rb.begin() + static_cast<std::ptrdiff_t>(best_j), g);
    for (std::size_t r : {a, b})
    {
      mk_[r] = eval(r, routes_[r]);
      pl_[r] = plain(r, routes_[r]);
      refreshFinal(r);
    }
    return true;
  }

  /// The perturbation of run(): a goal off the critical robot, then one off
  /// a random robot with goals.  False when no goal could move at all.
  bool kick(std::mt19937& rng)
  {
    const std::size_t nr = routes_.size();
    std::size_t crit = 0;
    for (std::size_t r = 1; r < nr; ++r)
      if (mk_[r] > mk_[crit])
        crit = r;
    bool moved = false;
    for (int attempt = 0; attempt < 2; ++attempt)
    {
      std::size_t a = crit;
      if (attempt == 1)
      {
        std::vector<std::size_t> busy;
        for (std::size_t r = 0; r < nr; ++r)
          if (!routes_[r].empty())
            busy.push_back(r);
        if (busy.empty())
          break;
        a = busy[rng() % busy.size()];
      }
      if (routes_[a].empty())
        continue;
      const std::size_t pos = rng() % routes_[a].size();
      moved = kickGoal(rng, a, pos) || moved;
    }
    return moved;
  }

  /// Travel time of robot r from node `from` (kStartNode or a goal) to goal
  /// `to`, memoised in a dense table when it fits (kMaxCache entries).
  double T(std::size_t r, long from, std::size_t to) const
  {
    const std::size_t ng = mission_.goals.size();
    double* slot = nullptr;
    if (!cache_.empty())
    {
      slot = &cache_[(r * (ng + 1) + (from == kStartNode ? ng : static_cast<std::size_t>(from))) * ng + to];
      if (!std::isnan(*slot))
        return *slot;
    }
    const Location a = from == kStartNode ? Location{Location::Kind::kStart, r}
                                          : Location{Location::Kind::kGoal, static_cast<std::size_t>(from)};
    const double t = sanitizeTravel(travel_(r, a, Location{Location::Kind::kGoal, to}));
    if (slot)
      *slot = t;
    return t;
  }
  double T(std::size_t r, std::size_t from, std::size_t to) const { return T(r, static_cast<long>(from), to); }
  double dur(std::size_t g) const { return mission_.goals[g].duration; }

  /// The estimate of one robot's route: energy-aware when it has a model.
  double eval(std::size_t r, const std::vector<std::size_t>& route) const
  {
    work_ += route.size() + 1;
    if (detours(r))
      return estimateRoute(mission_, travel_, r, route).makespan;
    return routeMakespan(mission_, travel_, r, route);
  }

  /// The estimate without energy detours: a lower bound of eval() (a
  /// recharge detour is never shorter than the leg it replaces).
  double plain(std::size_t r, const std::vector<std::size_t>& route) const
  {
    return detours(r) ? routeMakespan(mission_, travel_, r, route) : mk_[r];
  }

  /// Whether robot r's estimate counts detours (energy or data model).
  bool detours(std::size_t r) const
  {
    const Robot& rb = mission_.robots[r];
    return rb.energy.enabled() || (rb.data.enabled() && !mission_.surface_points.empty());
  }

  /// Time check every 256 candidate evaluations: the budget is a safety net, counted
  /// in this process's CPU time (a loaded machine gives the search the same work,
  /// so the same allocation, only later), with a wall-clock limit behind it.
  bool tick()
  {
    ++work_;
    if ((++evaluations_ & 255u) == 0 &&
        (double(std::clock() - cpu0_) >= cpu_budget_ || std::chrono::steady_clock::now() >= deadline_))
      out_of_time_ = true;
    return !out_of_time_;
  }

  void prepareScan()
  {
    order_.resize(mk_.size());
    std::iota(order_.begin(), order_.end(), 0);
    // Critical (largest makespan) robots first; ties by index: deterministic.
    std::stable_sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) { return mk_[a] > mk_[b]; });
    keyOf(mk_, &cur_inf_, &cur_max_, &cur_sum_);
    eps_ = 1e-9 * (1.0 + cur_max_);
    exact_only_ = cur_inf_ > 0;
  }

  /// (robots with an infeasible estimate, max and sum of the finite ones).
  static void keyOf(const std::vector<double>& mk, int* inf, double* mx, double* sum)
  {
    *inf = 0;
    *mx = 0.0;
    *sum = 0.0;
    for (double v : mk)
    {
      if (!(v < kInf))
      {
        ++*inf;
        continue;
      }
      *mx = std::max(*mx, v);
      *sum += v;
    }
  }

  /// Largest makespan of the robots other than a and b.
  double maxExcluding(std::size_t a, std::size_t b) const
  {
    for (std::size_t r : order_)
      if (r != a && r != b)
        return mk_[r];
    return 0.0;
  }

  bool better(double new_max, double new_sum) const
  {
    return new_max < cur_max_ - eps_ || (new_max <= cur_max_ && new_sum < cur_sum_ - eps_);
  }

  /// Cheap O(1) pre-filter of a move changing robot a's plain (energy-blind)
  /// makespan by da and robot b's by db (b may equal a; db is then ignored).
  /// With energy models the changed robots are bounded below by their plain
  /// makespans (detours only add), so a move the bound rejects cannot pass
  /// the exact check; with an infeasible robot every candidate goes to it.
  bool promising(std::size_t a, double da, std::size_t b, double db) const
  {
    // the deltas assume the route order; a robot with a final goal is counted in
    // another order (finals last): the exact check decides
    if (exact_only_ || fin_[a] || fin_[b])
      return true;
    if (!energy_)
    {
      if (a == b)
        return promising(std::max(maxExcluding(a, a), mk_[a] + da), cur_sum_ + da);
      return promising(std::max({maxExcluding(a, b), mk_[a] + da, mk_[b] + db}), cur_sum_ + da + db);
    }
    const double na = pl_[a] + da;
    if (a == b)
      return promising(std::max(maxExcluding(a, a), na), cur_sum_ - mk_[a] + na);
    const double nb = pl_[b] + db;
    return promising(std::max({maxExcluding(a, b), na, nb}), cur_sum_ - mk_[a] - mk_[b] + na + nb);
  }
  bool promising(double new_max, double new_sum) const { return new_max < kInf && better(new_max, new_sum); }

  /// Replace the routes of robots a and b (a may equal b) if the exact
  /// re-evaluation confirms the estimate; returns whether it did.
  bool commit(std::size_t a, std::vector<std::size_t> ra, std::size_t b, std::vector<std::size_t> rb)
  {
    const double ma = eval(a, ra);
    const double mb = a == b ? ma : eval(b, rb);
    std::vector<double>& mk = scratch_;
    mk = mk_;
    mk[a] = ma;
    mk[b] = mb;
    int new_inf = 0;
    double new_max = 0.0, new_sum = 0.0;
    keyOf(mk, &new_inf, &new_max, &new_sum);
    if (new_inf > cur_inf_ || (new_inf == cur_inf_ && !better(new_max, new_sum)))
      return false;
    routes_[a] = std::move(ra);
    mk_[a] = ma;
    pl_[a] = plain(a, routes_[a]);
    refreshFinal(a);
    if (a != b)
    {
      routes_[b] = std::move(rb);
      mk_[b] = mb;
      pl_[b] = plain(b, routes_[b]);
      refreshFinal(b);
    }
    return true;
  }

  /// Whether robot r's route holds a final goal (fin_[r]).
  void refreshFinal(std::size_t r)
  {
    fin_[r] = 0;
    for (std::size_t g : routes_[r])
      fin_[r] = fin_[r] || mission_.goals[g].final;
  }

  /// Travel inside route[i, i+len) for robot r (consecutive goals).
  double inner(std::size_t r, const std::vector<std::size_t>& route, std::size_t i, std::size_t len) const
  {
    double t = 0.0;
    for (std::size_t k = i + 1; k < i + len; ++k)
      t += T(r, route[k - 1], route[k]);
    return t;
  }

  /// Move a segment of 1..kMaxSegment consecutive goals from robot a to a
  /// robot b capable of all of them (any position, order kept).
  bool relocateBetween(std::size_t a)
  {
    {
      const std::vector<std::size_t>& ra = routes_[a];
      for (std::size_t i = 0; i < ra.size(); ++i)
        for (std::size_t len = 1; len <= kMaxSegment && i + len <= ra.size(); ++len)
        {
          const std::size_t first = ra[i], last = ra[i + len - 1];
          const long prev = i == 0 ? kStartNode : static_cast<long>(ra[i - 1]);
          double durs = 0.0;
          for (std::size_t k = i; k < i + len; ++k)
            durs += dur(ra[k]);
          double rem = -T(a, prev, first) - inner(a, ra, i, len) - durs;
          if (i + len < ra.size())
            rem += T(a, prev, ra[i + len]) - T(a, last, ra[i + len]);
          if (!(rem < kInf))
            continue;
          for (std::size_t b = 0; b < routes_.size(); ++b)
          {
            if (b == a)
              continue;
            bool ok = true;
            for (std::size_t k = i; k < i + len && ok; ++k)
              ok = cap_.can(ra[k], b);
            if (!ok)
              continue;
            const double in_b = inner(b, ra, i, len);
            const std::vector<std::size_t>& rb = routes_[b];
            for (std::size_t j = 0; j <= rb.size(); ++j)
            {
              if (!tick())
                return false;
              const long bprev = j == 0 ? kStartNode : static_cast<long>(rb[j - 1]);
              double ins = T(b, bprev, first) + in_b + durs;
              if (j < rb.size())
                ins += T(b, last, rb[j]) - T(b, bprev, rb[j]);
              if (!promising(a, rem, b, ins))
                continue;
              std::vector<std::size_t> na = ra, nb = rb;
              na.erase(na.begin() + static_cast<std::ptrdiff_t>(i), na.begin() + static_cast<std::ptrdiff_t>(i + len));
              nb.insert(nb.begin() + static_cast<std::ptrdiff_t>(j), ra.begin() + static_cast<std::ptrdiff_t>(i),
                        ra.begin() + static_cast<std::ptrdiff_t>(i + len));
              if (commit(a, std::move(na), b, std::move(nb)))
                return true;
            }
          }
        }
    }
    return false;
  }

  /// Delta of robot r's makespan when the goal at position i becomes h.
  double replaceDelta(std::size_t r, std::size_t i, std::size_t h) const
  {
    const std::vector<std::size_t>& route = routes_[r];
    const std::size_t g = route[i];
    const long prev = i == 0 ? kStartNode : static_cast<long>(route[i - 1]);
    double d = T(r, prev, h) + dur(h) - T(r, prev, g) - dur(g);
    if (i + 1 < route.size())
      d += T(r, static_cast<long>(h), route[i + 1]) - T(r, static_cast<long>(g), route[i + 1]);
    return d;
  }

  /// Exchange two goals between robots a and b (each capable of the other's).
  bool swapBetween(std::size_t a)
  {
      for (std::size_t b = 0; b < routes_.size(); ++b)
      {
        if (b == a)
          continue;
        for (std::size_t i = 0; i < routes_[a].size(); ++i)
          for (std::size_t j = 0; j < routes_[b].size(); ++j)
          {
            const std::size_t ga = routes_[a][i], gb = routes_[b][j];
            if (!cap_.can(gb, a) || !cap_.can(ga, b))
              continue;
            if (!tick())
              return false;
            const double da = replaceDelta(a, i, gb), db = replaceDelta(b, j, ga);
            if (!promising(a, da, b, db))
              continue;
            std::vector<std::size_t> na = routes_[a], nb = routes_[b];
            na[i] = gb;
            nb[j] = ga;
            if (commit(a, std::move(na), b, std::move(nb)))
              return true;
          }
      }
    return false;
  }

  /// Plain makespan of robot r doing route[k, end) from goal `from`
  /// (kStartNode = its start), for every k: out[k], out[route.size()] = 0.
  void tailTimes(std::size_t r, const std::vector<std::size_t>& route, std::vector<double>* out) const
  {
    const std::size_t n = route.size();
    out->assign(n + 1, 0.0);
    for (std::size_t k = n; k-- > 0;)
      (*out)[k] = dur(route[k]) + (k + 1 < n ? T(r, route[k], route[k + 1]) + (*out)[k + 1] : 0.0);
  }

  /// 2-opt* (tail exchange): robot a keeps route[0, i) and takes b's
  /// route[j, end), b keeps its route[0, j) and takes a's tail (either tail
  /// may be empty).  Moves a whole run of goals (e.g. a cluster of nearby
  /// goals a route ends with) between robots in one step, which the segment
  /// moves of relocateBetween() can only do through worse intermediate states.
  bool exchangeTails(std::size_t a)
  {
    const std::vector<std::size_t>& ra = routes_[a];
    const std::size_t na = ra.size();
    std::vector<double> pre_a(na + 1, 0.0);  // plain makespan of a's first i goals
    for (std::size_t i = 0; i < na; ++i)
      pre_a[i + 1] = pre_a[i] + T(a, i == 0 ? kStartNode : static_cast<long>(ra[i - 1]), ra[i]) + dur(ra[i]);
    std::vector<double> a_in_b, b_in_a;  // tail times of a's route under b, of b's under a
    for (std::size_t b = 0; b < routes_.size(); ++b)
    {
      if (b == a)
        continue;
      const std::vector<std::size_t>& rb = routes_[b];
      const std::size_t nb = rb.size();
      // tail i of a is doable by b (and tail j of b by a) when every goal of it is
      std::vector<char> a_ok(na + 1, 1), b_ok(nb + 1, 1);
      for (std::size_t k = na; k-- > 0;)
        a_ok[k] = a_ok[k + 1] && cap_.can(ra[k], b);
      for (std::size_t k = nb; k-- > 0;)
        b_ok[k] = b_ok[k + 1] && cap_.can(rb[k], a);
      tailTimes(b, ra, &a_in_b);
      tailTimes(a, rb, &b_in_a);
      std::vector<double> pre_b(nb + 1, 0.0);
      for (std::size_t j = 0; j < nb; ++j)
        pre_b[j + 1] = pre_b[j] + T(b, j == 0 ? kStartNode : static_cast<long>(rb[j - 1]), rb[j]) + dur(rb[j]);
      for (std::size_t i = 0; i <= na; ++i)
      {
        if (!a_ok[i])
          continue;
        const long pa = i == 0 ? kStartNode : static_cast<long>(ra[i - 1]);
        for (std::size_t j = 0; j <= nb; ++j)
        {
          if (!b_ok[j] || (i == na && j == nb))  // (0, 0): the robots trade their routes
            continue;
          if (!tick())
            return false;
          const long pb = j == 0 ? kStartNode : static_cast<long>(rb[j - 1]);
          const double new_a = pre_a[i] + (j < nb ? T(a, pa, rb[j]) + b_in_a[j] : 0.0);
          const double new_b = pre_b[j] + (i < na ? T(b, pb, ra[i]) + a_in_b[i] : 0.0);
          if (!promising(a, new_a - pl_[a], b, new_b - pl_[b]))
            continue;
          std::vector<std::size_t> xa(ra.begin(), ra.begin() + static_cast<std::ptrdiff_t>(i));
          std::vector<std::size_t> xb(rb.begin(), rb.begin() + static_cast<std::ptrdiff_t>(j));
          xa.insert(xa.end(), rb.begin() + static_cast<std::ptrdiff_t>(j), rb.end());
          xb.insert(xb.end(), ra.begin() + static_cast<std::ptrdiff_t>(i), ra.end());
          if (commit(a, std::move(xa), b, std::move(xb)))
            return true;
        }
      }
    }
    return false;
  }

  /// Or-opt: move one goal to another position of the same robot.
  bool moveWithin(std::size_t a)
  {
    {
      const std::vector<std::size_t>& ra = routes_[a];
      const std::size_t n = ra.size();
      for (std::size_t i = 0; i < n; ++i)
      {
        const std::size_t g = ra[i];
        const long prev = i == 0 ? kStartNode : static_cast<long>(ra[i - 1]);
        double rem = -T(a, prev, g);
        if (i + 1 < n)
          rem += T(a, prev, ra[i + 1]) - T(a, g, ra[i + 1]);
        // Positions j in the route without goal i (n - 1 goals).
        auto at = [&](std::size_t k) { return ra[k < i ? k : k + 1]; };
        for (std::size_t j = 0; j < n; ++j)
        {
          if (j == i)  // same order as now
            continue;
          if (!tick())
            return false;
          const long p = j == 0 ? kStartNode : static_cast<long>(at(j - 1));
          double ins = T(a, p, g);
          if (j < n - 1)
            ins += T(a, g, at(j)) - T(a, p, at(j));
          const double d = rem + ins;
          if (!promising(a, d, a, 0.0))
            continue;
          std::vector<std::size_t> na = ra;
          na.erase(na.begin() + static_cast<std::ptrdiff_t>(i));
          na.insert(na.begin() + static_cast<std::ptrdiff_t>(j), g);
          if (commit(a, std::move(na), a, {}))
            return true;
        }
      }
    }
    return false;
  }

  /// 2-opt: reverse the segment [i, j] (>= 3 goals) of one robot's order;
  /// travel may be asymmetric, so both directions of the inner edges are summed.
  bool reverseWithin(std::size_t a)
  {
    {
      const std::vector<std::size_t>& ra = routes_[a];
      const std::size_t n = ra.size();
      for (std::size_t i = 0; i + 2 < n; ++i)
      {
        const long prev = i == 0 ? kStartNode : static_cast<long>(ra[i - 1]);
        double fwd = T(a, ra[i], ra[i + 1]), bwd = T(a, ra[i + 1], ra[i]);
        for (std::size_t j = i + 2; j < n; ++j)
        {
          fwd += T(a, ra[j - 1], ra[j]);
          bwd += T(a, ra[j], ra[j - 1]);
          if (!tick())
            return false;
          double d = T(a, prev, ra[j]) - T(a, prev, ra[i]) + bwd - fwd;
          if (j + 1 < n)
            d += T(a, ra[i], ra[j + 1]) - T(a, ra[j], ra[j + 1]);
          if (!promising(a, d, a, 0.0))
            continue;
          std::vector<std::size_t> na = ra;
          std::reverse(na.begin() + static_cast<std::ptrdiff_t>(i), na.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          if (commit(a, std::move(na), a, {}))
            return true;
        }
      }
    }
    return false;
  }

  mutable std::vector<double> cache_;
  const Mission& mission_;
  const AllocationConfig& config_;
  const TravelTimeFn& travel_;
  CapabilityMatrix cap_;
  std::vector<std::vector<std::size_t>> routes_;
  std::vector<double> mk_;
  std::vector<double> pl_;  ///< plain (energy-blind) makespans, lower bounds of mk_
  std::vector<char> fin_;   ///< per robot: its route holds a final goal
  std::vector<std::size_t> order_;
  double cur_max_ = 0.0, cur_sum_ = 0.0, eps_ = 0.0;
  int cur_inf_ = 0;
  bool energy_ = false, exact_only_ = false;
  std::vector<double> scratch_;
  std::clock_t cpu0_;
  double cpu_budget_;  ///< in clock() ticks
  std::chrono::steady_clock::time_point deadline_;
  unsigned long evaluations_ = 0;
  mutable unsigned long work_ = 0;  ///< candidates tried + goals of exact route evaluations
  bool out_of_time_ = false;
};

}  // namespace

Status improveAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                         std::vector<RobotAllocation>* state, ImprovementStats* stats)
{
  const auto t0 = std::chrono::steady_clock::now();
  if (state->size() != mission.robots.size())
    return Status::error("improvement: state has " + std::to_string(state->size()) + " robots, mission has " +
                         std::to_string(mission.robots.size()));
  std::vector<std::vector<std::size_t>> routes;
  for (std::size_t r = 0; r < state->size(); ++r)
  {
    for (std::size_t g : (*state)[r].goals)
      if (g >= mission.goals.size())
        return Status::error("improvement: robot '" + mission.robots[r].name + "' holds goal index " +
                             std::to_string(g) + " out of range");
    routes.push_back((*state)[r].goals);
  }
  ImprovementStats st;
  Improver imp(mission, config, travel, std::move(routes));
  st.makespan_before = imp.maxMakespan();
  imp.run(&st);
  st.makespan_after = imp.maxMakespan();
  for (std::size_t r = 0; r < state->size(); ++r)
  {
    RobotAllocation& ra = (*state)[r];
    std::vector<std::size_t> scratch;
    ra.goals = finalsLast(mission, imp.routes()[r], &scratch);
    const RouteEstimate est = estimateRoute(mission, travel, r, ra.goals);
    ra.makespan = est.makespan;
    ra.travel = est.travel;
    ra.recharges = est.recharges;
    ra.recharge_time = est.recharge_time;
    ra.energy_feasible = est.feasible;
    ra.broadcasts = est.broadcasts;
    ra.broadcast_time = est.broadcast_time;
    ra.position = ra.goals.empty() ? Location{Location::Kind::kStart, r}
                                   : Location{Location::Kind::kGoal, ra.goals.back()};
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  *stats = st;
  return Status::success();
}

}  // namespace dhrta
