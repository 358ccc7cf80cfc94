"""The knowledge base keeps its state in its data folder after every change and a
respawned node (same launch) restores it: the core's save/restore, and the node's
services writing it (their handlers called directly: no master needed)."""
import os

from dhrta.rosplan.config import KnowledgeBaseConfig
from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, KnowledgeBase, Update

from support import DOMAIN, KB_PROBLEM, small_kb


def test_save_and_restore_give_back_the_same_state(tmp_path):
    kb = small_kb()
    assert kb.update_array([Update(ADD_KNOWLEDGE, Knowledge.fact("image_taken", ["poi2"]))])[0]
    kb.advance_time(1e9)                     # TILs applied and dropped as a running node would
    path = str(tmp_path / "knowledge_base.json")
    kb.save(path, "run-1")
    again = KnowledgeBase(kb.domain)
    assert again.restore(path, "run-1")
    assert again.state == kb.state and ("image_taken", "poi2") in again.state.facts
    assert again.state.metric == kb.state.metric and again.state.goals == kb.state.goals
    # a state saved by another launch, or a missing file, is not taken
    other = KnowledgeBase(kb.domain)
    assert not other.restore(path, "run-2") and not other.state.instances
    assert not other.restore(str(tmp_path / "none.json"), "run-1")
    assert not [n for n in os.listdir(str(tmp_path)) if n != "knowledge_base.json"]   # no temporary left


def test_the_node_keeps_its_state_and_a_respawn_restores_it(tmp_path):
    from dhrta_msgs.srv import KnowledgeUpdateServiceArrayRequest
    from dhrta.rosplan.convert_ros import knowledge_to_msg
    from dhrta.rosplan.knowledge_base_ros import KnowledgeBaseNode
    params = {"domain_path": DOMAIN, "problem_path": KB_PROBLEM, "data_path": str(tmp_path / "auv1")}
    cfg = KnowledgeBaseConfig.from_params(params.get, "/auv1/")
    assert cfg.state_path == str(tmp_path / "auv1" / "knowledge_base.json")
    node = KnowledgeBaseNode(KnowledgeBase.from_files(cfg.domain_path, cfg.problem_path), cfg)
    node.run_tag = "run-1"
    req = KnowledgeUpdateServiceArrayRequest(update_type=[ADD_KNOWLEDGE],
                                             knowledge=[knowledge_to_msg(Knowledge.fact("image_taken", ["poi2"]))])
    assert node.on_update_array(req).success
    # respawned: the node starts from its problem file again, then takes the kept state
    fresh = KnowledgeBase.from_files(cfg.domain_path, cfg.problem_path)
    assert ("image_taken", "poi2") not in fresh.state.facts
    assert fresh.restore(cfg.state_path, "run-1")
    assert fresh.state == node.kb.state
    node.on_clear(None)
    assert KnowledgeBase(fresh.domain).restore(cfg.state_path, "run-1")
    cleared = KnowledgeBase(fresh.domain)
    cleared.restore(cfg.state_path, "run-1")
    assert not cleared.state.instances
    # without ~data_path nothing is written
    assert KnowledgeBaseConfig.from_params({"domain_path": DOMAIN}.get, "/auv1/").state_path == ""
