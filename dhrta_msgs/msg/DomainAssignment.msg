# ROSPlan's rosplan_knowledge_msgs/DomainAssignment, unchanged (same definition, same MD5).
# A message used to store the numeric effects of an action
# Can be grounded or ungrounded

uint8 ASSIGN   = 0
uint8 INCREASE  = 1
uint8 DECREASE = 2
uint8 SCALE_UP = 3
uint8 SCALE_DOWN = 4
uint8 ASSIGN_CTS = 5

uint8 assign_type

DomainFormula LHS
ExprComposite RHS

bool grounded
