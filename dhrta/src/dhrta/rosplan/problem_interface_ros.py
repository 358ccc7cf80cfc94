"""``problem_interface`` node: writes the problem from the knowledge base.

Parameters: ``~knowledge_base`` (default ``knowledge_base``, resolved in the
node's namespace), ``~data_path`` (default ``/tmp/dhrta/<namespace>/``),
``~problem_path`` (default ``problem.pddl``, relative to data_path),
``~problem_name`` (default ``<namespace>_problem``), ``~service_timeout``.

Services: ``~problem_generation_server`` (std_srvs/Empty, as ROSPlan; a failure is
a service error, never a silent success) and ``~problem_generation_server_params``
(ProblemService). Topic: ``~problem_instance`` (std_msgs/String, latched).
"""
from __future__ import annotations

import sys
import threading

import rospy
from dhrta_msgs.srv import ProblemService, ProblemServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from dhrta.rosplan.config import ConfigError, ProblemInterfaceConfig, _inside
from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable
from dhrta.rosplan.problem_interface import ProblemError, build_problem, state_from_items, write_problem_file
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node


class ProblemInterfaceNode:
    def __init__(self, cfg: ProblemInterfaceConfig):
        self.cfg = cfg
        self.kb = KnowledgeBaseClient(cfg.knowledge_base, cfg.service_timeout)
        self.lock = threading.Lock()
        self.pub = None
        self.services = []

    def advertise(self) -> None:
        self.pub = rospy.Publisher("~problem_instance", String, queue_size=1, latch=True)
        self.services.append(rospy.Service("~problem_generation_server", Empty, self.on_generate))
        self.services.append(rospy.Service("~problem_generation_server_params", ProblemService, self.on_params))

    def generate(self, path: str) -> str:
        """Write the problem to ``path``; its text. Raises ProblemError or
        KnowledgeBaseUnavailable."""
        with self.lock:
            kb = self.kb
            state = state_from_items(kb.instances(), kb.propositions(), kb.functions(), kb.goals(),
                                     kb.timed_knowledge(), kb.metric())
            now = kb.time()  # timed initial literals are written relative to now
            problem = build_problem(kb.domain_name(), state, self.cfg.problem_name, now=now)
            text = write_problem_file(problem, path)
        rospy.loginfo("problem %s written to %s (%d objects, %d init entries, %d goals)", problem.name, path,
                      len(problem.objects), len(problem.init), len(state.goals))
        return text

    def on_generate(self, _req):
        try:
            text = self.generate(self.cfg.problem_path)
        except (ProblemError, KnowledgeBaseUnavailable) as exc:
            rospy.logerr("problem generation failed: %s", exc)
            raise rospy.ServiceException("problem generation failed: %s" % exc)
        self.pub.publish(String(data=text))
        return EmptyResponse()

    def on_params(self, req):
        path = _inside(self.cfg.data_path, req.problem_path) if req.problem_path.strip() else self.cfg.problem_path
        try:
            text = self.generate(path)
        except (ProblemError, KnowledgeBaseUnavailable) as exc:
            rospy.logerr("problem generation failed: %s", exc)
            return ProblemServiceResponse(problem_generated=False, message=str(exc))
        if req.problem_string_response_topic.strip():
            pub = rospy.Publisher(req.problem_string_response_topic.strip(), String, queue_size=1, latch=True)
            pub.publish(String(data=text))
        else:
            self.pub.publish(String(data=text))
        return ProblemServiceResponse(problem_generated=True, message=path)


def main() -> None:
    cli.node_cli("problem_interface", "One AUV's ROSPlan-style problem interface: the KB as a PDDL problem.")
    init_node("problem_interface")
    try:
        cfg = ProblemInterfaceConfig.from_params(lambda n, d: rospy.get_param("~" + n, d), rospy.get_namespace())
    except ConfigError as exc:
        rospy.logfatal("problem_interface: %s", exc)
        sys.stderr.write("problem_interface: %s\n" % exc)
        sys.exit(cli.EXIT_BAD_INPUT)
    node = ProblemInterfaceNode(cfg)
    node.advertise()
    rospy.loginfo("problem interface: knowledge base %s, problem %s", node.kb.prefix, cfg.problem_path)
    rospy.spin()
