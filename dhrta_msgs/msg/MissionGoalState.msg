# One goal of a mission (MissionStatus).
string name
string type                   # take-image, inspect-valve, ...
string waypoint
string robot                  # "" while unallocated
string status                 # pending | allocated | achieved | failed | unallocated | unachievable
float64 time                  # mission s when achieved or failed, -1 before
string reason                 # why it failed / is unallocated
