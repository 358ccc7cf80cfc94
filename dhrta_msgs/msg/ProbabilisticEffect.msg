# ROSPlan's rosplan_knowledge_msgs/ProbabilisticEffect, unchanged (same definition, same MD5).
# Message used to represent a Probabilistic effect 
ExprComposite   probability
DomainFormula[] add_effects # Add effects
DomainFormula[] del_effects # Del effects
DomainAssignment[] assign_effects # Assign effects, mainly used for RDDL Discrete distribution