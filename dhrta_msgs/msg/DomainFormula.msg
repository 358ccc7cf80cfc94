# A predicate, function or operator signature of the domain (ROSPlan's
# rosplan_knowledge_msgs/DomainFormula): key = parameter name (without '?'),
# value = its type.
string name
diagnostic_msgs/KeyValue[] typed_parameters
