# A node's side of auv_sim's lock-step handshake (auv_sim/README.md, "Lock-step"),
# published on /sim/lockstep. The simulator advances /clock only while every node
# has reacted to every work message sent to it (per channel: handled == sent),
# no node holds the clock, and a node whose wake time has come has acknowledged it.
string node                # the sender, unique per node
uint32 session             # new when the node (re)starts: its counters start again at 0
float64 stamp              # the latest /clock time (s) the node has fully reacted to
float64 wake               # the /clock time (s) at which it next needs to act; <= 0: none
bool hold                  # busy with work that takes no mission time: do not advance
string[] sent_channels     # work messages this node sent, per channel (counted before sending)
uint64[] sent
string[] handled_channels  # work messages this node received and fully reacted to, per channel
uint64[] handled
