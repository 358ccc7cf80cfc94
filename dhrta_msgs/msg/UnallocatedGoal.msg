# A goal that no robot was given, and why.
string goal
string reason    # e.g. "no robot has capability 'magnetometer'"
