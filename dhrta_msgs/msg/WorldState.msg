# auv_sim: the world's mission-relevant state (topic /sim/world_state, latched,
# and service /sim/get_world_state).  Entries of the record lists are target names.
Header header
dhrta_msgs/ValveState[] valves
string[] imaged            # waypoints imaged (take-image)
string[] rock_sampled      # waypoints (take-rock-sample)
string[] soil_sampled      # waypoints (take-soil-sample)
string[] identified        # structures (identify-structure)
string[] inspected         # valves (inspect-valve)
string[] manipulated       # valves (manipulate-valve)
string[] broadcasts        # "<vehicle>@<surface point>" per broadcast
