# A Robot Distribution region (k-means cluster of goal positions).
int32 id                        # index, as used in goal_region / robot_region
geometry_msgs/Point centroid    # mean of its goals' positions
string[] goals                  # names of its goals
int32[] weights                 # w(r, S): goals of this region robot r can do, aligned with the request robots
string robot                    # robot assigned to it, "" if none
