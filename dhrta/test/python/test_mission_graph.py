"""dhrta.system.mission_graph: one ROS graph, missions in a row. Each runs on the
world reset to its start (same makespan, every goal confirmed by the simulator),
a centralised mission after another one has its plans executed (their ids are new
to the executors), and stopping the graph leaves no process behind."""
import json
import os
import shutil

import yaml

from ci_deps import required
from support import pid_alive

from dhrta.system.mission_graph import MissionGraph

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")


def _report(out):
    with open(os.path.join(out, "report", "report.json")) as f:
        return json.load(f)


@required(shutil.which("roslaunch") is not None and os.path.isdir(os.path.join(ROOT, "devel")),
          "roslaunch and the devel space (make build; source devel/setup.bash)")
def test_two_missions_on_one_graph(tmp_path):
    g = MissionGraph(SMALL, str(tmp_path / "graph"))
    g.start(180.0)
    pids = [p.pid for p in g.children.procs]
    try:
        doc = yaml.safe_load(open(SMALL))
        doc["coordination"] = "centralised"
        central = str(tmp_path / "small_centralised.yaml")
        with open(central, "w") as f:
            yaml.safe_dump(doc, f)
        reps = []
        for k, mission in enumerate((SMALL, SMALL, central, central)):
            out = str(tmp_path / ("m%d" % k))
            # the second and fourth without figures, as Experiment 3 runs them
            code, _wall, msg = g.run(mission, out, 240.0, plots=k % 2 == 0)
            assert code == 0, (k, msg, open(os.path.join(out, "coordinator.log")).read()[-3000:])
            reps.append(_report(out))
            pngs = [f for f in os.listdir(os.path.join(out, "report")) if f.endswith(".png")]
            assert len(pngs) == (3 if k % 2 == 0 else 0), (k, pngs)
        assert g.alive() and g.missions == 4
    finally:
        g.stop()
    first, second = reps[:2]
    c1, c2 = reps[2:]
    assert c1["totals"]["makespan"] > 0 and abs(c1["totals"]["makespan"] - c2["totals"]["makespan"]) < 0.02 * c1["totals"]["makespan"]
    for rep in reps:
        t = rep["totals"]
        assert rep["complete"] and t["achieved"] == t["goals"] == 8
        assert t["confirmed_by_sim"] == 8      # by the world state of this mission, not the one before
    # the vehicles, batteries and world were back at the start: the same mission again
    a, b = first["totals"]["makespan"], second["totals"]["makespan"]
    assert abs(a - b) / a < 0.02, (a, b)
    assert abs(first["totals"]["plan_makespan"] - second["totals"]["plan_makespan"]) < 1e-3
    assert not g.alive()
    assert not [p for p in pids if pid_alive(p)]
