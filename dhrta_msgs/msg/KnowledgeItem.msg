# One piece of knowledge of a knowledge base: ROSPlan's
# rosplan_knowledge_msgs/KnowledgeItem, unchanged (same definition, same MD5):
# an instance (object), a fact (predicate), a function value, an expression
# (the metric) or an inequality.
uint8 INSTANCE = 0
uint8 FACT = 1
uint8 FUNCTION = 2
uint8 EXPRESSION = 3
uint8 INEQUALITY = 4

uint8 knowledge_type

# Time at which this knowledge becomes true. dhrta: mission seconds since the
# knowledge base's time origin (its state/time service), carried as a time;
# > 0 on a FACT makes it a timed initial literal, applied when it falls due.
time initial_time

# The knowledge is explicitly false (a negative fact, a negative goal, a
# deleting timed initial literal).
bool is_negative

#---------
# INSTANCE
#---------
string instance_type
string instance_name

#----------------------
# PREDICATE OR FUNCTION
#----------------------
# Predicate or function name; arguments as key = parameter name in the domain
# (without '?'), value = object. Keys may be left empty: then positional.
string attribute_name
diagnostic_msgs/KeyValue[] values

#---------
# FUNCTION
#---------
float64 function_value

# How function_value is applied by an update.
uint8 AP_ASSIGN = 0
uint8 AP_INCREASE = 1
uint8 AP_DECREASE = 2
uint8 AP_SCALE_UP = 3
uint8 AP_SCALE_DOWN = 4
uint8 AP_ASSIGN_CTS = 5

uint8 assign_op

#-----------
# EXPRESSION
#-----------
# The metric: optimization is "minimize" or "maximize", expr the expression in
# prefix notation. dhrta also reads and writes the PDDL text of the expression:
# attribute_name = optimization, values[0].value = e.g. "(total-time)".
string optimization
ExprComposite expr

#-----------
# INEQUALITY
#-----------
DomainInequality ineq
