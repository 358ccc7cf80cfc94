/// \file lockstep.cpp
/// \brief Lock-step handshake bookkeeping (see lockstep.h).

#include "auv_sim/lockstep.h"

#include <set>

namespace auv_sim
{

std::int64_t Lockstep::balance(const std::string& channel) const
{
  std::int64_t b = 0;
  auto own = own_sent_.find(channel);
  if (own != own_sent_.end())
    b -= static_cast<std::int64_t>(own->second);
  for (const auto& [name, a] : acks_)
  {
    auto s = a.sent.find(channel);
    if (s != a.sent.end())
      b -= static_cast<std::int64_t>(s->second);
    auto h = a.handled.find(channel);
    if (h != a.handled.end())
      b += static_cast<std::int64_t>(h->second);
  }
  return b;
}

void Lockstep::rebase(const LockstepAck& ack)
{
  std::set<std::string> channels;
  for (const auto& [c, n] : ack.sent)
    channels.insert(c);
  for (const auto& [c, n] : ack.handled)
    channels.insert(c);
  for (const auto& c : channels)
    offset_[c] = balance(c);
}

void Lockstep::update(const LockstepAck& ack, double wall)
{
  heard_[ack.node] = wall;
  auto it = acks_.find(ack.node);
  if (it == acks_.end() || it->second.session == ack.session)
  {
    acks_[ack.node] = ack;
    return;
  }
  // restarted: what the old process had in flight is lost, and its counts start
  // again at 0: count every channel it or the new one uses from here
  LockstepAck channels = it->second;
  for (const auto& [c, n] : ack.sent)
    channels.sent[c] = n;
  for (const auto& [c, n] : ack.handled)
    channels.handled[c] = n;
  acks_[ack.node] = ack;
  rebase(channels);
}

void Lockstep::sent(const std::string& channel)
{
  ++own_sent_[channel];
}

bool Lockstep::mayAdvance(double now, std::string* why, std::vector<std::string>* nodes) const
{
  if (nodes)
    nodes->clear();
  std::set<std::string> received;  // channels with a registered receiver
  for (const auto& [name, a] : acks_)
  {
    if (a.hold)
    {
      if (why)
        *why = name + " holds the clock";
      if (nodes)
        nodes->push_back(name);
      return false;
    }
    if (a.wake > 0.0 && a.wake <= now + kEps && a.stamp < now - kEps)
    {
      if (why)
        *why = name + " has not reacted to its wake time " + std::to_string(a.wake);
      if (nodes)
        nodes->push_back(name);
      return false;
    }
    for (const auto& [c, n] : a.handled)
      received.insert(c);
  }
  for (const auto& c : received)
  {
    auto off = offset_.find(c);
    const std::int64_t b = balance(c) - (off == offset_.end() ? 0 : off->second);
    // b > 0: more handled than counted senders sent -- a sender that takes no part
    // (a test or a tool publishing by hand); it must not stop the clock
    if (b < 0)
    {
      if (why)
        *why = "channel " + c + ": messages not yet handled";
      if (nodes)
        for (const auto& [name, a] : acks_)
          if (a.handled.count(c))
            nodes->push_back(name);
      return false;
    }
  }
  return true;
}

bool Lockstep::anyAlive(const std::vector<std::string>& nodes, double wall, double silence) const
{
  for (const auto& n : nodes)
  {
    auto h = heard_.find(n);
    if (h != heard_.end() && wall - h->second <= silence)
      return true;
  }
  return false;
}

double Lockstep::limit(double now) const
{
  double t = std::numeric_limits<double>::infinity();
  for (const auto& [name, a] : acks_)
    if (a.wake > now + kEps && a.wake < t)
      t = a.wake;
  return t;
}

}  // namespace auv_sim
