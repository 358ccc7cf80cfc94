#pragma once
/// \file energy.h
/// \brief Battery bookkeeping of one vehicle (no ROS).
///
/// The energy model of the paper's PDDL domain (energy consumed per distance
/// travelled and per action, recharge at a dock at a given rate), made continuous:
/// level -= per_metre * metres while moving, level -= per_action_second * seconds
/// while acting, level += rate * seconds while recharging, with
/// 0 <= level <= capacity always.  Reaching 0 empties the battery: the simulator
/// then stops the vehicle and reports "battery empty".

#include "auv_sim/mission.h"

namespace auv_sim
{

class Battery
{
public:
  explicit Battery(const EnergySpec& spec) : spec_(spec), level_(spec.initial) {}

  double level() const { return level_; }
  double capacity() const { return spec_.capacity; }
  bool empty() const { return level_ <= 0.0; }
  bool full() const { return level_ >= spec_.capacity; }
  const EnergySpec& spec() const { return spec_; }

  /// Draw energy for `metres` travelled. \return the energy actually drawn.
  double drawDistance(double metres) { return draw(spec_.per_metre * metres); }
  /// Draw energy for `seconds` of an action. \return the energy actually drawn.
  double drawAction(double seconds) { return draw(spec_.per_action_second * seconds); }
  /// Recharge at `rate` for `seconds`, up to capacity. \return the energy added.
  double charge(double rate, double seconds);
  /// Draw `amount` (>= 0), never below zero. \return the energy actually drawn.
  double draw(double amount);

private:
  EnergySpec spec_;
  double level_;
};

}  // namespace auv_sim
