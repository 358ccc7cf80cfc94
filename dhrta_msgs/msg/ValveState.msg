# auv_sim: one valve of a BOP structure.
string name
string structure
string state    # "open" | "closed"
