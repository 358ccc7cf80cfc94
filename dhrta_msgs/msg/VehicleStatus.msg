# auv_sim: state of one simulated vehicle (topic /<vehicle>/status).
Header header                 # frame `world`, sim time
string name
geometry_msgs/Pose pose       # ENU, z up
float64 surge                 # m/s
float64 battery               # energy units
float64 battery_capacity
string mode                   # idle | following | acting | failed | battery-empty
string activity               # running task ("follow_path", "take-image wp3", ...) or ""
float64 odometer              # m travelled since the start
bool failed                   # stopped: fail_vehicle (for good) or battery empty (until recharged at a dock)
string failure_reason
