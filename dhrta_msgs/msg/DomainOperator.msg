# ROSPlan's rosplan_knowledge_msgs/DomainOperator, unchanged (same definition, same MD5).
# A message used to represent an ungrounded operator in the domain.

# (1) name and parameters
DomainFormula formula

# (2) duration constraint


# (3) effect lists
DomainFormula[] at_start_add_effects
DomainFormula[] at_start_del_effects
DomainFormula[] at_end_add_effects
DomainFormula[] at_end_del_effects
DomainAssignment[] at_start_assign_effects
DomainAssignment[] at_end_assign_effects
ProbabilisticEffect[] probabilistic_effects

# (4) conditions
DomainFormula[] at_start_simple_condition
DomainFormula[] over_all_simple_condition
DomainFormula[] at_end_simple_condition
DomainFormula[] at_start_neg_condition
DomainFormula[] over_all_neg_condition
DomainFormula[] at_end_neg_condition
DomainInequality[] at_start_comparison
DomainInequality[] at_end_comparison
DomainInequality[] over_all_comparison
