/// \file energy.cpp
/// \brief Battery bookkeeping (see energy.h).

#include "auv_sim/energy.h"

#include <algorithm>

namespace auv_sim
{

double Battery::draw(double amount)
{
  const double d = std::clamp(amount, 0.0, level_);
  level_ -= d;
  if (level_ < 1e-12)
    level_ = 0.0;
  return d;
}

double Battery::charge(double rate, double seconds)
{
  const double add = std::clamp(rate * seconds, 0.0, spec_.capacity - level_);
  level_ += add;
  return add;
}

}  // namespace auv_sim
