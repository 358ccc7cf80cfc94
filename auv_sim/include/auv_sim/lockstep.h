#pragma once
/// \file lockstep.h
/// \brief The simulator's side of the lock-step handshake, no ROS inside.
///
/// Every node that reacts to the simulation (dispatchers, executors, the mission
/// coordinator) reports an Ack: per channel (a topic or service name) how many work
/// messages it has sent and how many it has received and fully reacted to, the
/// latest clock time it has reacted to, when it next needs the clock, and whether
/// it holds the clock. The simulator may advance the clock past `now` only when
/// - no node holds it;
/// - on every channel that has a registered receiver, no message sent is still
///   unhandled (a sender counts a message before sending it, a receiver
///   after it has reacted, including what it sent in reaction: so a chain of
///   messages simulator -> executor -> dispatcher -> executor -> simulator keeps
///   some channel unequal until it has ended);
/// - every node whose wake time has come has acknowledged the current time;
/// and then only up to the earliest wake time still ahead (limit()).
/// A node that restarts (new session) has its channels re-based, so a lost
/// message of the old process does not block the clock for ever. Nodes repeat
/// their latest report about once a wall second: a node heard from recently is
/// alive (busy, not lost), and what it still has to handle is waited for. More handled
/// than sent (a sender that takes no part, e.g. a test publishing by hand) does
/// not stop the clock.

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace auv_sim
{

struct LockstepAck
{
  std::string node;
  std::uint32_t session = 0;
  double stamp = 0.0;
  double wake = 0.0;  ///< <= 0: none
  bool hold = false;
  std::map<std::string, std::uint64_t> sent;
  std::map<std::string, std::uint64_t> handled;
};

class Lockstep
{
public:
  /// A node's latest report (replaces its earlier one), heard at wall time `wall` (s).
  void update(const LockstepAck& ack, double wall = 0.0);

  /// The simulator itself sent one work message on `channel` (an action result).
  void sent(const std::string& channel);

  /// Whether the clock may advance past `now`; when not, `why` says what it waits for
  /// and `nodes` names the nodes it waits for (the holder, the node whose wake time
  /// has come, or the receivers of the channel with messages not yet handled).
  bool mayAdvance(double now, std::string* why = nullptr, std::vector<std::string>* nodes = nullptr) const;

  /// Whether any of `nodes` was heard from at most `silence` wall s before `wall`.
  bool anyAlive(const std::vector<std::string>& nodes, double wall, double silence) const;

  /// The earliest wake time after `now` (infinity: none).
  double limit(double now) const;

  /// Whether some node's wake time is still ahead of `now`.
  bool wakeAhead(double now) const { return limit(now) < std::numeric_limits<double>::infinity(); }

  std::size_t nodes() const { return acks_.size(); }

  /// Tolerance of time comparisons (clock stamps travel as ns).
  static constexpr double kEps = 1e-6;

private:
  void rebase(const LockstepAck& ack);
  std::int64_t balance(const std::string& channel) const;  ///< handled - sent, summed

  std::map<std::string, LockstepAck> acks_;
  std::map<std::string, double> heard_;  ///< wall s of each node's latest report
  std::map<std::string, std::uint64_t> own_sent_;
  std::map<std::string, std::int64_t> offset_;  ///< balance at the last re-base
};

}  // namespace auv_sim
