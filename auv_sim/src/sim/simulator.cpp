/// \file simulator.cpp
/// \brief The multi-AUV kinematic simulator (see simulator.h).

#include "auv_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace auv_sim
{

std::string SimConfig::validate() const
{
  if (!(dt > 0.0) || dt > 1.0)
    return "dt must be in (0, 1] s";
  if (!(action_radius > 0.0))
    return "action_radius must be > 0";
  if (!(follower.lookahead > 0.0))
    return "lookahead must be > 0";
  if (!(follower.acceptance_radius > 0.0))
    return "acceptance_radius must be > 0";
  if (!(follower.yaw_gain > 0.0) || !(follower.heave_gain >= 0.0))
    return "yaw_gain must be > 0 and heave_gain >= 0";
  return "";
}

std::string toString(TaskStatus s)
{
  switch (s)
  {
    case TaskStatus::Running:
      return "running";
    case TaskStatus::Succeeded:
      return "succeeded";
    case TaskStatus::Failed:
      return "failed";
    case TaskStatus::Preempted:
      return "preempted";
  }
  return "unknown";
}

std::string Simulator::mode(std::size_t i) const
{
  const VehicleState& s = vehicles_.at(i).state;
  if (s.failed)
    return "failed";
  if (s.battery_empty && s.task == 0)
    return "battery-empty";
  if (s.task == 0)
    return "idle";
  return reports_.at(s.task).kind == "follow_path" ? "following" : "acting";
}

Simulator::Simulator(const Mission& mission, const SimConfig& cfg)
  : cfg_(cfg), world_(mission, cfg.action_radius)
{
  const std::string bad = cfg_.validate();
  if (!bad.empty())
    throw std::invalid_argument("SimConfig: " + bad);
  water_.seabed_z = mission.seabed_z;
  for (const auto& spec : mission.vehicles)
  {
    Vehicle v{VehicleState{}, Battery(spec.energy), PathFollower(cfg_.follower), ActionType::TakeImage,
              ActionRequest{}, 0.0, 0.0};
    v.state.spec = spec;
    v.state.limits = KinematicLimits::fromSpec(spec);
    v.state.eta << spec.x, spec.y, std::clamp(spec.z, water_.seabed_z, water_.surface_z), 0.0, 0.0,
        wrapAngle(spec.yaw);
    v.state.battery_empty = v.battery.empty();
    if (v.state.battery_empty)
      v.state.failure_reason = "battery empty";
    vehicles_.push_back(std::move(v));
  }
}

int Simulator::index(const std::string& name) const
{
  for (std::size_t i = 0; i < vehicles_.size(); ++i)
    if (vehicles_[i].state.spec.name == name)
      return static_cast<int>(i);
  return -1;
}

std::string Simulator::activity(std::size_t i) const
{
  const Vehicle& v = vehicles_.at(i);
  if (v.state.task == 0)
    return "";
  const TaskReport& r = reports_.at(v.state.task);
  if (r.kind == "follow_path")
    return r.kind;
  return r.kind + (v.request.target.empty() ? "" : " " + v.request.target);
}

const TaskReport* Simulator::report(std::uint64_t id) const
{
  const auto it = reports_.find(id);
  return it == reports_.end() ? nullptr : &it->second;
}

StartResult Simulator::begin(Vehicle& v, const std::string& kind)
{
  if (v.state.task != 0)
    finish(v, TaskStatus::Preempted, "preempted by a new task (" + kind + ")");
  TaskReport r;
  r.id = next_id_++;
  r.vehicle = v.state.spec.name;
  r.kind = kind;
  r.started = time_;
  reports_[r.id] = r;
  v.state.task = r.id;
  v.energy_at_start = v.battery.level();
  return {true, "accepted", r.id};
}

void Simulator::finish(Vehicle& v, TaskStatus status, const std::string& message)
{
  if (v.state.task == 0)
    return;
  TaskReport& r = current(v);
  r.status = status;
  r.message = message;
  r.energy_delta = v.battery.level() - v.energy_at_start;
  if (status == TaskStatus::Succeeded)
    r.progress = 1.0;
  v.state.task = 0;
  v.state.nu.setZero();
  v.follower.clear();
}

StartResult Simulator::followPath(const std::string& vehicle, const std::vector<Eigen::Vector3d>& points,
                                  double acceptance_radius)
{
  const int i = index(vehicle);
  if (i < 0)
    return refuse("unknown vehicle '" + vehicle + "'");
  Vehicle& v = vehicles_[i];
  if (v.state.failed)
    return refuse("vehicle failed: " + v.state.failure_reason);
  if (v.state.battery_empty)
    return refuse("battery empty");
  if (points.empty())
    return refuse("empty path");
  for (const auto& p : points)
    if (!p.allFinite() || p.z() > water_.surface_z + 1e-6 || p.z() < water_.seabed_z - 1e-6)
      return refuse("path point outside the water column (seabed " + std::to_string(water_.seabed_z) +
                    ", surface 0)");
  StartResult res = begin(v, "follow_path");
  v.follower = PathFollower(cfg_.follower);
  if (acceptance_radius > 0.0)
    v.follower.setAcceptanceRadius(acceptance_radius);
  v.follower.setPath(points, position(v));
  current(v).distance_remaining = v.follower.distanceRemaining();
  return res;
}

StartResult Simulator::performAction(const std::string& vehicle, const ActionRequest& req)
{
  const int i = index(vehicle);
  if (i < 0)
    return refuse("unknown vehicle '" + vehicle + "'");
  Vehicle& v = vehicles_[i];
  const auto type = parseActionType(req.type);
  if (!type)
    return refuse("unknown action type '" + req.type + "'");
  if (v.state.failed)
    return refuse("vehicle failed: " + v.state.failure_reason);
  if (v.state.battery_empty && *type != ActionType::Recharge)
    return refuse("battery empty");
  if (!std::isfinite(req.duration) || (req.duration < 0.0 && *type != ActionType::Recharge))
    return refuse("duration must be >= 0");
  const auto& caps = v.state.spec.capabilities;
  if (needsCapability(*type) && std::find(caps.begin(), caps.end(), req.type) == caps.end())
    return refuse(vehicle + " lacks the capability " + req.type);
  if (*type == ActionType::ManipulateValve && !req.argument.empty() && req.argument != "open" &&
      req.argument != "closed")
    return refuse("manipulate-valve argument must be 'open', 'closed' or '' (toggle)");
  const Outcome reach = world_.checkReach(*type, req.target, position(v));
  if (!reach.ok)
    return refuse(reach.message);
  StartResult res = begin(v, req.type);
  v.action = *type;
  v.request = req;
  v.dock_rate = 0.0;
  if (*type == ActionType::Recharge)
    v.dock_rate = world_.dockFor(req.target, position(v))->rate;
  return res;
}

bool Simulator::cancel(const std::string& vehicle, const std::string& why)
{
  const int i = index(vehicle);
  if (i < 0 || vehicles_[i].state.task == 0)
    return false;
  finish(vehicles_[i], TaskStatus::Preempted, why);
  return true;
}

Outcome Simulator::failVehicle(const std::string& vehicle, const std::string& reason)
{
  const int i = index(vehicle);
  if (i < 0)
    return Outcome::failure("unknown vehicle '" + vehicle + "'");
  Vehicle& v = vehicles_[i];
  if (v.state.failed)
    return Outcome::failure(vehicle + " has already failed: " + v.state.failure_reason);
  v.state.failed = true;
  v.state.failure_reason = reason.empty() ? "failure injected" : reason;
  finish(v, TaskStatus::Failed, "vehicle failed: " + v.state.failure_reason);
  v.state.nu.setZero();
  return Outcome::success(vehicle + " failed: " + v.state.failure_reason);
}

void Simulator::step()
{
  for (auto& v : vehicles_)
    stepVehicle(v);
  ++steps_;
  time_ = static_cast<double>(steps_) * cfg_.dt;
}

void Simulator::advance(double seconds)
{
  const double end = time_ + seconds;
  while (time_ + 0.5 * cfg_.dt <= end)
    step();
}

void Simulator::stepVehicle(Vehicle& v)
{
  const double dt = cfg_.dt;
  if (v.state.task == 0 || v.state.failed)
  {
    v.state.nu.setZero();
    return;
  }
  TaskReport& r = current(v);
  r.elapsed += dt;

  if (r.kind == "follow_path")
  {
    const KinematicCommand cmd = v.follower.update(v.state.eta, v.state.limits);
    r.progress = v.follower.progress();
    r.distance_remaining = v.follower.distanceRemaining();
    r.cross_track_error = v.follower.crossTrackError();
    if (v.follower.arrived())
    {
      finish(v, TaskStatus::Succeeded, "arrived");
      return;
    }
    v.state.nu = saturate(cmd, v.state.eta, v.state.limits);
    const Vector6 next = integrate(v.state.eta, v.state.nu, dt, water_, v.state.limits);
    const double metres = (next.head<3>() - v.state.eta.head<3>()).norm();
    const double needed = v.battery.spec().per_metre * metres;
    if (needed > v.battery.level() && needed > 0.0)
    {
      // The battery runs out inside this step: move only the part it pays for.
      const double frac = v.battery.level() / needed;
      v.state.eta.head<3>() += frac * (next.head<3>() - v.state.eta.head<3>());
      v.state.odometer += frac * metres;
      r.distance_travelled += frac * metres;
      v.battery.draw(v.battery.level());
    }
    else
    {
      v.state.eta = next;
      v.state.odometer += metres;
      r.distance_travelled += metres;
      v.battery.drawDistance(metres);
    }
    if (v.battery.empty())
    {
      v.state.battery_empty = true;
      v.state.failure_reason = "battery empty";
      finish(v, TaskStatus::Failed, "battery empty");
    }
    return;
  }

  // Timed actions: the vehicle holds its pose.
  v.state.nu.setZero();
  const ActionRequest& req = v.request;
  if (v.action == ActionType::Recharge)
  {
    v.battery.charge(v.dock_rate, dt);
    v.state.battery_empty = false;
    if (v.state.failure_reason == "battery empty")
      v.state.failure_reason.clear();
    const bool done = req.duration > 0.0 ? r.elapsed >= req.duration - 1e-9 : v.battery.full();
    r.progress = req.duration > 0.0 ? std::min(1.0, r.elapsed / req.duration)
                                    : v.battery.level() / v.battery.capacity();
    if (done)
      finish(v, TaskStatus::Succeeded, "recharged to " + std::to_string(v.battery.level()));
    return;
  }
  const double need = std::min(dt, std::max(0.0, req.duration - (r.elapsed - dt)));
  v.battery.drawAction(need);
  if (v.battery.empty() && v.battery.spec().per_action_second > 0.0)
  {
    v.state.battery_empty = true;
    v.state.failure_reason = "battery empty";
    finish(v, TaskStatus::Failed, "battery empty");
    return;
  }
  r.progress = req.duration > 0.0 ? std::min(1.0, r.elapsed / req.duration) : 1.0;
  if (r.elapsed >= req.duration - 1e-9)
  {
    const Outcome out = world_.apply(v.action, req.target, req.argument, v.state.spec.name, position(v));
    finish(v, out.ok ? TaskStatus::Succeeded : TaskStatus::Failed, out.message);
  }
}

}  // namespace auv_sim
