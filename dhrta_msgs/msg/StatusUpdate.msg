# ROSPlan's rosplan_knowledge_msgs/StatusUpdate, unchanged (same definition, same MD5).
# A message used to publish a status notification from the Knowledge Base
# This status notifies that the KB has been updated.

string last_update_client
time last_update_time

