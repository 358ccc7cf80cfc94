# One piece of knowledge of a knowledge base (after ROSPlan's
# rosplan_knowledge_msgs/KnowledgeItem): an instance (object), a fact
# (predicate), a function value, or an expression (used for the metric).
uint8 INSTANCE = 0
uint8 FACT = 1
uint8 FUNCTION = 2
uint8 EXPRESSION = 3
uint8 INEQUALITY = 4

uint8 knowledge_type

# Time at which this knowledge becomes true, in mission seconds since the
# knowledge base's time origin (see its state/time service); > 0 on a FACT
# makes it a timed initial literal, applied to the state when it falls due.
float64 initial_time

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
# How function_value is applied by an update (ROSPlan's DomainAssignment codes).
uint8 ASSIGN = 0
uint8 INCREASE = 1
uint8 DECREASE = 2
uint8 SCALE_UP = 3
uint8 SCALE_DOWN = 4
uint8 assign_op

#-----------
# EXPRESSION (metric only here)
#-----------
# attribute_name is "minimize" or "maximize"; values[0].value is the PDDL
# expression text, e.g. "(total-time)".
