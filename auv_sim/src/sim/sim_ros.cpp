/// \file sim_ros.cpp
/// \brief ROS wrapper of the simulator (see sim_ros.h).

#include "auv_sim/sim_ros.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ros/callback_queue.h>

#include <Eigen/Geometry>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/BatteryState.h>
#include <visualization_msgs/MarkerArray.h>
#include <dhrta_msgs/VehicleStatus.h>

namespace auv_sim
{

namespace
{
geometry_msgs::Quaternion quaternion(const Vector6& eta)
{
  const Eigen::Quaterniond q(rotationR(eta(3), eta(4), eta(5)));
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}
}  // namespace

std::string SimRosConfig::load(const ros::NodeHandle& pnh, SimRosConfig& c)
{
  if (!pnh.getParam("mission", c.mission_path) || c.mission_path.empty())
    return "~mission (path of the mission YAML) is required";
  pnh.param("speed_factor", c.speed_factor, c.speed_factor);
  pnh.param("fast_as_possible", c.fast, c.fast);
  pnh.param("fast", c.fast, c.fast);
  pnh.param("lockstep", c.lockstep, c.lockstep);
  pnh.param("lockstep_timeout", c.lockstep_timeout, c.lockstep_timeout);
  pnh.param("lockstep_busy_timeout", c.lockstep_busy_timeout, c.lockstep_busy_timeout);
  pnh.param("state_rate", c.state_rate, c.state_rate);
  pnh.param("publish_rate", c.publish_rate, c.publish_rate);
  pnh.param("tick_rate", c.tick_rate, c.tick_rate);
  pnh.param("fast_steps_per_tick", c.fast_steps_per_tick, c.fast_steps_per_tick);
  pnh.param("dt", c.sim.dt, c.sim.dt);
  pnh.param("action_radius", c.sim.action_radius, c.sim.action_radius);
  pnh.param("acceptance_radius", c.sim.follower.acceptance_radius, c.sim.follower.acceptance_radius);
  pnh.param("lookahead", c.sim.follower.lookahead, c.sim.follower.lookahead);
  if (!(c.speed_factor > 0.0) || !std::isfinite(c.speed_factor))
    return "~speed_factor must be > 0";
  if (!(c.publish_rate > 0.0) || !(c.tick_rate > 0.0) || !(c.state_rate > 0.0))
    return "~publish_rate, ~state_rate and ~tick_rate must be > 0";
  if (!(c.lockstep_timeout > 0.0))
    return "~lockstep_timeout must be > 0";
  if (!(c.lockstep_busy_timeout >= c.lockstep_timeout))
    return "~lockstep_busy_timeout must be >= ~lockstep_timeout";
  if (c.fast_steps_per_tick < 1)
    return "~fast_steps_per_tick must be >= 1";
  const std::string bad = c.sim.validate();
  return bad.empty() ? "" : "~" + bad;
}

SimRos::SimRos(ros::NodeHandle nh, const SimRosConfig& cfg, const Mission& mission)
  : nh_(nh), cfg_(cfg), sim_(mission, cfg.sim)
{
  nh_.param("/use_sim_time", use_sim_time_, false);
  // latched: a node that starts while the lock-step clock stands still still learns the time
  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/sim/markers", 1);
  world_pub_ = nh_.advertise<dhrta_msgs::WorldState>("/sim/world_state", 1, true);
  fail_srv_ = nh_.advertiseService("/sim/fail_vehicle", &SimRos::onFail, this);
  world_srv_ = nh_.advertiseService("/sim/get_world_state", &SimRos::onGetWorld, this);
  reset_srv_ = nh_.advertiseService("/sim/reset", &SimRos::onReset, this);
  if (cfg_.lockstep)
    ack_sub_ = nh_.subscribe("/sim/lockstep", 1000, &SimRos::onAck, this);

  io_.resize(sim_.vehicleCount());
  for (std::size_t i = 0; i < io_.size(); ++i)
  {
    VehicleIO& v = io_[i];
    v.name = sim_.vehicle(i).spec.name;
    ros::NodeHandle vnh(nh_, "/" + v.name);
    // latched: a node that connects while the lock-step clock stands still gets the state at once
    v.odom = vnh.advertise<nav_msgs::Odometry>("pose_gt", 10, true);
    v.battery = vnh.advertise<sensor_msgs::BatteryState>("battery", 10, true);
    v.status = vnh.advertise<dhrta_msgs::VehicleStatus>("status", 10, true);
    v.follow = std::make_unique<FollowServer>(vnh, "follow_path", false);
    v.follow->registerGoalCallback([this, i]() { onFollowGoal(i); });
    v.follow->registerPreemptCallback([this, i]() { onFollowPreempt(i); });
    v.follow->start();
    v.act = std::make_unique<ActServer>(vnh, "perform_action", false);
    v.act->registerGoalCallback([this, i]() { onActGoal(i); });
    v.act->registerPreemptCallback([this, i]() { onActPreempt(i); });
    v.act->start();
  }
  ROS_INFO("auv_sim: mission '%s', %zu vehicles, dt %.3f s, %s%s", mission.name.c_str(), io_.size(), cfg_.sim.dt,
           cfg_.fast ? "fast" : ("speed factor " + std::to_string(cfg_.speed_factor)).c_str(),
           cfg_.lockstep ? ", lock-step" : "");
}

SimRos::~SimRos()
{
  for (auto& v : io_)
  {
    v.follow->shutdown();
    v.act->shutdown();
  }
}

ros::Time SimRos::stamp() const
{
  return use_sim_time_ ? ros::Time(now()) : ros::Time::now();
}

void SimRos::onFollowGoal(std::size_t i)
{
  VehicleIO& v = io_[i];
  const auto goal = v.follow->acceptNewGoal();
  std::vector<Eigen::Vector3d> pts;
  bool frame_ok = goal->path.header.frame_id.empty() || goal->path.header.frame_id == "world";
  for (const auto& p : goal->path.poses)
  {
    pts.emplace_back(p.pose.position.x, p.pose.position.y, p.pose.position.z);
    if (!p.header.frame_id.empty() && p.header.frame_id != "world")
      frame_ok = false;
  }
  StartResult s;
  if (!frame_ok)
    s = {false, "path must be in frame 'world'", 0};
  else
    s = sim_.followPath(v.name, pts, goal->acceptance_radius);
  if (!s.accepted)
  {
    dhrta_msgs::FollowPathResult r;
    r.success = false;
    r.message = s.message;
    v.follow_task = 0;
    lockstep_.sent("/" + v.name + "/follow_path/result");
    v.follow->setAborted(r, s.message);
    ROS_WARN("%s: follow_path refused: %s", v.name.c_str(), s.message.c_str());
    return;
  }
  v.follow_task = s.id;
  ROS_INFO("%s: follow_path with %zu poses (task %lu)", v.name.c_str(), pts.size(),
           static_cast<unsigned long>(s.id));
}

void SimRos::onFollowPreempt(std::size_t i)
{
  VehicleIO& v = io_[i];
  if (v.follow->isNewGoalAvailable())
    return;  // the goal callback takes over
  const TaskReport* r = sim_.report(v.follow_task);
  if (r && r->status == TaskStatus::Running)
    sim_.cancel(v.name, "preempted");
  dhrta_msgs::FollowPathResult res;
  res.success = false;
  res.message = "preempted";
  if (r)
  {
    res.distance_travelled = r->distance_travelled;
    res.duration = r->elapsed;
  }
  v.follow_task = 0;
  lockstep_.sent("/" + v.name + "/follow_path/result");
  v.follow->setPreempted(res, "preempted");
}

void SimRos::onActGoal(std::size_t i)
{
  VehicleIO& v = io_[i];
  const auto goal = v.act->acceptNewGoal();
  const ActionRequest req{goal->action_type, goal->target, goal->argument, goal->duration};
  const StartResult s = sim_.performAction(v.name, req);
  if (!s.accepted)
  {
    dhrta_msgs::PerformActionResult r;
    r.success = false;
    r.message = s.message;
    v.act_task = 0;
    lockstep_.sent("/" + v.name + "/perform_action/result");
    v.act->setAborted(r, s.message);
    ROS_WARN("%s: %s %s refused: %s", v.name.c_str(), req.type.c_str(), req.target.c_str(), s.message.c_str());
    return;
  }
  v.act_task = s.id;
  ROS_INFO("%s: %s %s for %.1f s (task %lu)", v.name.c_str(), req.type.c_str(), req.target.c_str(), req.duration,
           static_cast<unsigned long>(s.id));
}

void SimRos::onActPreempt(std::size_t i)
{
  VehicleIO& v = io_[i];
  if (v.act->isNewGoalAvailable())
    return;
  const TaskReport* r = sim_.report(v.act_task);
  if (r && r->status == TaskStatus::Running)
    sim_.cancel(v.name, "preempted");
  dhrta_msgs::PerformActionResult res;
  res.success = false;
  res.message = "preempted";
  if (r)
    res.energy_delta = r->energy_delta;
  v.act_task = 0;
  lockstep_.sent("/" + v.name + "/perform_action/result");
  v.act->setPreempted(res, "preempted");
}

bool SimRos::onFail(dhrta_msgs::SimFailVehicle::Request& req, dhrta_msgs::SimFailVehicle::Response& res)
{
  const Outcome o = sim_.failVehicle(req.vehicle, req.reason);
  res.success = o.ok;
  res.message = o.message;
  if (o.ok)
  {
    ROS_WARN("auv_sim: %s", o.message.c_str());
    // the latched status says "failed" before anyone hears of the aborted task (the
    // lock-step clock may stand still until the failure is handled)
    publishState();
  }
  pollTasks(false);  // answer the aborted goals at once
  return true;
}

bool SimRos::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  if (taskRunning())
  {
    res.success = false;
    res.message = "a task is running";
    return true;
  }
  // the clock goes on (ROS time never runs backwards): the new run starts at the offset
  offset_ += sim_.time();
  sim_ = Simulator(sim_.mission(), cfg_.sim);
  world_revision_ = ~0ul;
  publishWorldIfChanged();
  publishState();
  res.success = true;
  res.message = "mission '" + sim_.mission().name + "' restarted at " + std::to_string(now()) + " s";
  ROS_INFO("auv_sim: %s", res.message.c_str());
  return true;
}

bool SimRos::onGetWorld(dhrta_msgs::SimGetWorldState::Request&, dhrta_msgs::SimGetWorldState::Response& res)
{
  res.state = worldMsg();
  return true;
}

void SimRos::pollTasks(bool feedback)
{
  for (std::size_t i = 0; i < io_.size(); ++i)
  {
    VehicleIO& v = io_[i];
    if (v.follow_task != 0)
    {
      const TaskReport* r = sim_.report(v.follow_task);
      if (r->status == TaskStatus::Running)
      {
        if (feedback && v.follow->isActive())
        {
          dhrta_msgs::FollowPathFeedback fb;
          fb.progress = r->progress;
          fb.distance_remaining = r->distance_remaining;
          fb.cross_track_error = r->cross_track_error;
          v.follow->publishFeedback(fb);
        }
      }
      else
      {
        dhrta_msgs::FollowPathResult res;
        res.success = r->status == TaskStatus::Succeeded;
        res.message = r->message;
        res.distance_travelled = r->distance_travelled;
        res.duration = r->elapsed;
        v.follow_task = 0;
        if (v.follow->isActive())
        {
          lockstep_.sent("/" + v.name + "/follow_path/result");
          if (res.success)
            v.follow->setSucceeded(res, r->message);
          else
            v.follow->setAborted(res, r->message);
        }
        ROS_INFO("%s: follow_path %s: %s", v.name.c_str(), toString(r->status).c_str(), r->message.c_str());
      }
    }
    if (v.act_task != 0)
    {
      const TaskReport* r = sim_.report(v.act_task);
      if (r->status == TaskStatus::Running)
      {
        if (feedback && v.act->isActive())
        {
          dhrta_msgs::PerformActionFeedback fb;
          fb.progress = r->progress;
          v.act->publishFeedback(fb);
        }
      }
      else
      {
        dhrta_msgs::PerformActionResult res;
        res.success = r->status == TaskStatus::Succeeded;
        res.message = r->message;
        res.energy_delta = r->energy_delta;
        v.act_task = 0;
        if (v.act->isActive())
        {
          lockstep_.sent("/" + v.name + "/perform_action/result");
          if (res.success)
            v.act->setSucceeded(res, r->message);
          else
            v.act->setAborted(res, r->message);
        }
        ROS_INFO("%s: %s %s: %s", v.name.c_str(), r->kind.c_str(), toString(r->status).c_str(), r->message.c_str());
      }
    }
  }
}

void SimRos::publishState()
{
  const ros::Time t = stamp();
  for (std::size_t i = 0; i < io_.size(); ++i)
  {
    const VehicleState& s = sim_.vehicle(i);
    const std::string child = io_[i].name + "/base_link";
    nav_msgs::Odometry od;
    od.header.stamp = t;
    od.header.frame_id = "world";
    od.child_frame_id = child;
    od.pose.pose.position.x = s.eta(0);
    od.pose.pose.position.y = s.eta(1);
    od.pose.pose.position.z = s.eta(2);
    od.pose.pose.orientation = quaternion(s.eta);
    od.twist.twist.linear.x = s.nu(0);
    od.twist.twist.linear.y = s.nu(1);
    od.twist.twist.linear.z = s.nu(2);
    od.twist.twist.angular.x = s.nu(3);
    od.twist.twist.angular.y = s.nu(4);
    od.twist.twist.angular.z = s.nu(5);
    io_[i].odom.publish(od);

    geometry_msgs::TransformStamped tf;
    tf.header = od.header;
    tf.child_frame_id = child;
    tf.transform.translation.x = s.eta(0);
    tf.transform.translation.y = s.eta(1);
    tf.transform.translation.z = s.eta(2);
    tf.transform.rotation = od.pose.pose.orientation;
    tf_.sendTransform(tf);

    // charge and capacity in the mission's energy units (BatteryState says Ah)
    sensor_msgs::BatteryState b;
    b.header = od.header;
    b.charge = sim_.battery(i);
    b.capacity = b.design_capacity = sim_.batteryOf(i).capacity();
    b.percentage = b.capacity > 0 ? b.charge / b.capacity : NAN;
    b.voltage = b.current = b.temperature = NAN;
    b.power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_UNKNOWN;
    b.power_supply_health = (s.battery_empty ? sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_DEAD
                                             : sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_GOOD);
    b.power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_UNKNOWN;
    b.present = true;
    b.location = io_[i].name;
    io_[i].battery.publish(b);

    dhrta_msgs::VehicleStatus st;
    st.header = od.header;
    st.name = io_[i].name;
    st.pose = od.pose.pose;
    st.surge = s.nu(0);
    st.battery = sim_.battery(i);
    st.battery_capacity = sim_.batteryOf(i).capacity();
    st.mode = sim_.mode(i);
    st.activity = sim_.activity(i);
    st.odometer = s.odometer;
    st.failed = s.failed || s.battery_empty;
    st.failure_reason = s.failure_reason;
    io_[i].status.publish(st);
  }
}

dhrta_msgs::WorldState SimRos::worldMsg() const
{
  const World& w = sim_.world();
  dhrta_msgs::WorldState m;
  m.header.stamp = stamp();
  m.header.frame_id = "world";
  for (const auto& [name, state] : w.valveStates())
  {
    dhrta_msgs::ValveState v;
    v.name = name;
    v.structure = w.valveStructure(name);
    v.state = state;
    m.valves.push_back(v);
  }
  m.imaged.assign(w.imaged().begin(), w.imaged().end());
  m.rock_sampled.assign(w.rockSampled().begin(), w.rockSampled().end());
  m.soil_sampled.assign(w.soilSampled().begin(), w.soilSampled().end());
  m.identified.assign(w.identified().begin(), w.identified().end());
  m.inspected.assign(w.inspected().begin(), w.inspected().end());
  m.manipulated.assign(w.manipulated().begin(), w.manipulated().end());
  m.broadcasts = w.broadcasts();
  return m;
}

void SimRos::publishWorldIfChanged()
{
  if (sim_.world().revision() == world_revision_)
    return;
  world_revision_ = sim_.world().revision();
  world_pub_.publish(worldMsg());
}

void SimRos::publishMarkers()
{
  if (markers_pub_.getNumSubscribers() == 0)
    return;
  visualization_msgs::MarkerArray arr;
  const ros::Time t = stamp();
  const Mission& m = sim_.mission();
  auto base = [&](const std::string& ns, int id, int type) {
    visualization_msgs::Marker mk;
    mk.header.stamp = t;
    mk.header.frame_id = "world";
    mk.ns = ns;
    mk.id = id;
    mk.type = type;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.orientation.w = 1.0;
    return mk;
  };
  for (std::size_t i = 0; i < io_.size(); ++i)
  {
    const VehicleState& s = sim_.vehicle(i);
    auto mk = base("vehicles", static_cast<int>(i), visualization_msgs::Marker::ARROW);
    mk.pose.position.x = s.eta(0);
    mk.pose.position.y = s.eta(1);
    mk.pose.position.z = s.eta(2);
    mk.pose.orientation = quaternion(s.eta);
    mk.scale.x = 3.0;
    mk.scale.y = 0.8;
    mk.scale.z = 0.8;
    mk.color = s.failed ? color(0.3f, 0.3f, 0.3f) : color(1.0f, 0.8f, 0.0f);
    arr.markers.push_back(mk);
    auto label = base("vehicle_labels", static_cast<int>(i), visualization_msgs::Marker::TEXT_VIEW_FACING);
    label.pose.position = mk.pose.position;
    label.pose.position.z += 2.0;
    label.scale.z = 1.5;
    label.color = color(1, 1, 1);
    label.text = io_[i].name + " " + sim_.mode(i);
    arr.markers.push_back(label);
    auto path = base("paths", static_cast<int>(i), visualization_msgs::Marker::LINE_STRIP);
    path.scale.x = 0.3;
    path.color = color(0.2f, 0.6f, 1.0f);
    for (const auto& p : sim_.currentPath(i))
    {
      geometry_msgs::Point q;
      q.x = p.x();
      q.y = p.y();
      q.z = p.z();
      path.points.push_back(q);
    }
    if (path.points.size() < 2)
      path.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(path);
  }
  int id = 0;
  for (const auto& s : m.structures)
  {
    auto mk = base("structures", id, visualization_msgs::Marker::CYLINDER);
    mk.pose.position.x = s.x;
    mk.pose.position.y = s.y;
    mk.pose.position.z = m.seabed_z + s.height / 2.0;
    mk.scale.x = mk.scale.y = 2.0 * s.radius;
    mk.scale.z = s.height;
    mk.color = color(0.6f, 0.6f, 0.6f, 0.8f);
    arr.markers.push_back(mk);
    int k = 0;
    for (const auto& v : s.valves)
    {
      auto vm = base("valves", id * 100 + k, visualization_msgs::Marker::SPHERE);
      const double a = 2.0 * M_PI * k / std::max<std::size_t>(1, s.valves.size());
      vm.pose.position.x = s.x + s.radius * std::cos(a);
      vm.pose.position.y = s.y + s.radius * std::sin(a);
      vm.pose.position.z = m.seabed_z + 0.75 * s.height;
      vm.scale.x = vm.scale.y = vm.scale.z = 1.0;
      vm.color = sim_.world().valveState(v.name).value_or("closed") == "open" ? color(0, 1, 0) : color(1, 0, 0);
      arr.markers.push_back(vm);
      ++k;
    }
    ++id;
  }
  id = 0;
  for (const auto& w : m.waypoints)
  {
    auto mk = base("waypoints", id++, visualization_msgs::Marker::SPHERE);
    mk.pose.position.x = w.x;
    mk.pose.position.y = w.y;
    mk.pose.position.z = w.z;
    mk.scale.x = mk.scale.y = mk.scale.z = 0.8;
    const bool dock = std::any_of(m.docks.begin(), m.docks.end(), [&](const Dock& d) { return d.waypoint == w.name; });
    const bool surf = std::any_of(m.surface_points.begin(), m.surface_points.end(),
                                  [&](const SurfacePoint& s) { return s.waypoint == w.name; });
    mk.color = dock ? color(0, 1, 1) : surf ? color(1, 0, 1) : color(1, 1, 1, 0.6f);
    if (dock || surf)
      mk.scale.x = mk.scale.y = mk.scale.z = 2.0;
    arr.markers.push_back(mk);
  }
  markers_pub_.publish(arr);
}

bool SimRos::taskEnded() const
{
  for (const auto& v : io_)
  {
    for (std::uint64_t id : {v.follow_task, v.act_task})
      if (id != 0)
      {
        const TaskReport* r = sim_.report(id);
        if (r && r->status != TaskStatus::Running)
          return true;
      }
  }
  return false;
}

bool SimRos::taskRunning() const
{
  for (const auto& v : io_)
    if (v.follow_task != 0 || v.act_task != 0)
      return true;
  return false;
}

void SimRos::onAck(const dhrta_msgs::LockstepAck::ConstPtr& msg)
{
  LockstepAck a;
  a.node = msg->node;
  a.session = msg->session;
  a.stamp = msg->stamp;
  a.wake = msg->wake;
  a.hold = msg->hold;
  for (std::size_t k = 0; k < msg->sent_channels.size() && k < msg->sent.size(); ++k)
    a.sent[msg->sent_channels[k]] = msg->sent[k];
  for (std::size_t k = 0; k < msg->handled_channels.size() && k < msg->handled.size(); ++k)
    a.handled[msg->handled_channels[k]] = msg->handled[k];
  lockstep_.update(a, ros::WallTime::now().toSec());
}

void SimRos::publishClock()
{
  // this node's own clock first: the results' stamps are then the time they happened
  if (use_sim_time_)
    ros::Time::setNow(ros::Time(now()));
  rosgraph_msgs::Clock c;
  c.clock = ros::Time(now());
  clock_pub_.publish(c);
}

void SimRos::run()
{
  constexpr double kStartup = 1.0;  // sim s
  const double tick = 1.0 / cfg_.tick_rate;
  const double publish_period = 1.0 / cfg_.publish_rate;
  const double state_period = 1.0 / cfg_.state_rate;
  const double inf = std::numeric_limits<double>::infinity();
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  ros::WallTime last = ros::WallTime::now();
  ros::WallTime last_publish = last - ros::WallDuration(publish_period);
  ros::WallTime blocked_since = last;
  bool blocked = false;
  std::string blocked_why;
  double target = now();
  double next_state = now();
  const long max_steps = cfg_.fast ? cfg_.fast_steps_per_tick
                                   : static_cast<long>(std::ceil(10.0 * cfg_.speed_factor * tick / cfg_.sim.dt)) + 1;
  publishWorldIfChanged();
  publishState();
  publishClock();
  while (ros::ok())
  {
    const ros::WallTime wall = ros::WallTime::now();
    if (!cfg_.fast)
      target += cfg_.speed_factor * (wall - last).toSec();
    last = wall;
    const double t0 = now();
    std::string why;
    std::vector<std::string> waiting_on;
    bool may = !cfg_.lockstep || lockstep_.mayAdvance(t0, &why, &waiting_on);
    if (!may)
    {
      // the stall timer runs per reason. A node still heard from is busy (a loaded
      // machine), not lost: its hold is kept, and what it has to handle is waited for
      // up to ~lockstep_busy_timeout. A silent node (dead, or a lost message) is
      // given up on after ~lockstep_timeout.
      const double waited = (wall - blocked_since).toSec();
      const bool hold = why.find("holds the clock") != std::string::npos;
      const bool alive = lockstep_.anyAlive(waiting_on, wall.toSec(), cfg_.lockstep_timeout);
      if (!blocked || why != blocked_why || (hold && alive))
      {
        blocked = true;
        blocked_since = wall;
        blocked_why = why;
      }
      else if (waited > cfg_.lockstep_timeout && (!alive || waited > cfg_.lockstep_busy_timeout))
      {
        ROS_WARN("auv_sim: lock-step waited %.1f wall s at %.2f s (%s): going on", waited, t0, why.c_str());
        may = true;
        blocked_since = wall;
      }
      else if (waited > cfg_.lockstep_timeout)
        ROS_WARN_THROTTLE(cfg_.lockstep_timeout, "auv_sim: lock-step waits at %.2f s (%s; the node is alive)", t0,
                          why.c_str());
    }
    if (may)
      blocked = false;
    const double wake = cfg_.lockstep ? lockstep_.limit(t0) : inf;
    // fast and nothing can happen (no task runs, nobody waits for a time): stand still.
    // Not before kStartup s (actionlib's status timers run on ROS time: every server
    // has published its latched status once then) nor while no node takes part.
    const bool idle = cfg_.fast && cfg_.lockstep && t0 >= kStartup && lockstep_.nodes() > 0 && !taskRunning() &&
                      wake == inf;
    if (!may || idle)
    {
      target = t0;  // no burst of steps once released
      pollTasks(false);
      publishWorldIfChanged();
      queue->callAvailable(ros::WallDuration(std::min(tick, 0.01)));
      continue;
    }
    const double horizon = cfg_.fast ? inf : target;
    long n = 0;
    bool event = false;
    while (n < max_steps && now() + 0.5 * cfg_.sim.dt <= horizon && now() < wake - Lockstep::kEps)
    {
      sim_.step();
      ++n;
      if (now() >= next_state - Lockstep::kEps)
      {
        publishState();
        while (next_state <= now() + Lockstep::kEps)
          next_state += state_period;
      }
      if (cfg_.lockstep && taskEnded())
      {
        event = true;
        break;
      }
    }
    if (!cfg_.fast && n >= max_steps)
    {
      ROS_WARN_THROTTLE(10.0, "auv_sim: cannot keep up with speed_factor %.1f", cfg_.speed_factor);
      target = now();
    }
    const bool at_wake = now() >= wake - Lockstep::kEps;
    if (n > 0 && (event || at_wake || cfg_.fast))
      publishState();  // where the vehicles are when the nodes react
    if (n > 0)
      publishClock();
    const bool publish = (wall - last_publish).toSec() >= publish_period;
    pollTasks(publish);
    publishWorldIfChanged();
    if (publish)
    {
      last_publish = wall;
      publishMarkers();
    }
    if (cfg_.fast)
      ros::spinOnce();
    else
      queue->callAvailable(ros::WallDuration(std::max(0.0, tick - (ros::WallTime::now() - wall).toSec())));
  }
}

}  // namespace auv_sim
