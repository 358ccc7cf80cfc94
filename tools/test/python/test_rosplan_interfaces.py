"""dhrta_msgs's ROSPlan interfaces are ROSPlan's, to the byte that matters: the
MD5 sum ROS compares when a publisher meets a subscriber or a client a service
(it covers every field name and type and every constant's name, type and
value; comments do not count). ROSPlan's definitions are in tools/test/data/rosplan
(copied unchanged from KCL-Planning/ROSPlan)."""
import os

import genmsg.gentools
import genmsg.msg_loader as loader
import pytest
import roslib.message

REF = os.path.join(os.path.dirname(__file__), "..", "data", "rosplan")
SEARCH = {"rosplan_dispatch_msgs": [os.path.join(REF, "rosplan_dispatch_msgs", "msg")],
          "rosplan_knowledge_msgs": [os.path.join(REF, "rosplan_knowledge_msgs", "msg")],
          "diagnostic_msgs": ["/usr/share/diagnostic_msgs/msg"], "std_msgs": ["/usr/share/std_msgs/msg"]}

DISPATCH_MSGS = ["ActionDispatch", "ActionFeedback", "CompletePlan"]
KNOWLEDGE_MSGS = ["KnowledgeItem", "DomainFormula", "DomainOperator", "DomainAssignment", "DomainInequality",
                  "ExprBase", "ExprComposite", "ProbabilisticEffect", "StatusUpdate"]
#: the services of ROSPlan's knowledge base (rosplan_knowledge_base/src/KnowledgeBase.cpp)
KB_SRVS = ["GetDomainNameService", "GetDomainTypeService", "GetDomainAttributeService", "GetDomainOperatorService",
           "GetDomainOperatorDetailsService", "GetDomainPredicateDetailsService", "KnowledgeQueryService",
           "KnowledgeUpdateService", "KnowledgeUpdateServiceArray", "GetInstanceService", "GetAttributeService",
           "GetMetricService"]


def rosplan_md5(pkg, name, srv=False):
    ctx = loader.MsgContext.create_default()
    if srv:
        path = os.path.join(REF, pkg, "srv", name + ".srv")
        spec = loader.load_srv_from_file(ctx, path, "%s/%s" % (pkg, name))
    else:
        spec = loader.load_msg_by_type(ctx, "%s/%s" % (pkg, name), SEARCH)
    loader.load_depends(ctx, spec, SEARCH)
    return genmsg.gentools.compute_md5(ctx, spec)


@pytest.mark.parametrize("pkg,name", [("rosplan_dispatch_msgs", n) for n in DISPATCH_MSGS] +
                         [("rosplan_knowledge_msgs", n) for n in KNOWLEDGE_MSGS])
def test_message_is_rosplans(pkg, name):
    ours = roslib.message.get_message_class("dhrta_msgs/" + name)
    assert ours is not None, "dhrta_msgs/%s is missing" % name
    assert ours._md5sum == rosplan_md5(pkg, name), "dhrta_msgs/%s differs from %s/%s" % (name, pkg, name)


@pytest.mark.parametrize("name", KB_SRVS)
def test_knowledge_base_service_is_rosplans(name):
    ours = roslib.message.get_service_class("dhrta_msgs/" + name)
    assert ours is not None, "dhrta_msgs/%s is missing" % name
    assert ours._md5sum == rosplan_md5("rosplan_knowledge_msgs", name, srv=True), \
        "dhrta_msgs/%s differs from rosplan_knowledge_msgs/%s" % (name, name)


def test_a_changed_constant_changes_the_md5(tmp_path):
    """The comparison sees constants: ActionFeedback with our former numbering differs."""
    pkg = tmp_path / "rosplan_dispatch_msgs" / "msg"
    pkg.mkdir(parents=True)
    text = open(os.path.join(REF, "rosplan_dispatch_msgs", "msg", "ActionFeedback.msg")).read()
    (pkg / "ActionFeedback.msg").write_text(text.replace("ACTION_FAILED = 10", "ACTION_FAILED = 4"))
    ctx = loader.MsgContext.create_default()
    search = dict(SEARCH, rosplan_dispatch_msgs=[str(pkg)])
    spec = loader.load_msg_by_type(ctx, "rosplan_dispatch_msgs/ActionFeedback", search)
    loader.load_depends(ctx, spec, search)
    assert genmsg.gentools.compute_md5(ctx, spec) != rosplan_md5("rosplan_dispatch_msgs", "ActionFeedback")
