#!/usr/bin/env python3
"""rostest client of /dhrta/robots_distribution and /dhrta/goal_allocation.

The mission: three robots with one capability each (survey / sample / image),
goals in three clusters 1 km apart, one goal nobody can do.  Capabilities
force every goal, and along each cluster the nearest-first order is also the
shortest route, so the exact ordered goal lists and makespans are known.
"""
import math
import os
import subprocess
import unittest

import rospy
import rostest
import roslib.packages
from geometry_msgs.msg import Point
from dhrta_msgs.msg import Goal, RechargePoint, Robot, RobotAllocationState, RobotTravel, WaypointDistances
from dhrta_msgs.srv import GoalAllocation, GoalAllocationRequest, RobotsDistribution, RobotsDistributionRequest

PKG = "dhrta"
DURATION = 5.0


def robot(name, caps, x, y, speed=1.0, waypoint=""):
    return Robot(name=name, capabilities=list(caps), start=Point(x, y, 0.0), start_waypoint=waypoint, speed=speed)


def goal(name, cap, x, y, duration=DURATION):
    return Goal(name=name, type="task", waypoint="wp_" + name, position=Point(x, y, 0.0), capability=cap,
                duration=duration)


def mission():
    robots = [robot("auv1", ["survey"], 0, 0), robot("auv2", ["sample"], 1000, 0), robot("auv3", ["image"], 0, 1000)]
    goals = [
        goal("s3", "survey", 30, 0), goal("m1", "sample", 1010, 0), goal("i1", "image", 0, 1010),
        goal("s1", "survey", 10, 0), goal("m3", "sample", 1030, 0), goal("x1", "magnetometer", 0, 1030),
        goal("s2", "survey", 20, 0), goal("m2", "sample", 1020, 0), goal("i2", "image", 0, 1020),
    ]
    return robots, goals


class AllocationServicesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_allocation_services", anonymous=True)
        rospy.wait_for_service("/dhrta/robots_distribution", timeout=60.0)
        rospy.wait_for_service("/dhrta/goal_allocation", timeout=60.0)
        cls.rd = rospy.ServiceProxy("/dhrta/robots_distribution", RobotsDistribution)
        cls.ga = rospy.ServiceProxy("/dhrta/goal_allocation", GoalAllocation)

    def test_launch_loads_the_yaml(self):
        import yaml
        with open(os.path.join(roslib.packages.get_pkg_dir(PKG), "config", "allocation.yaml")) as f:
            expected = yaml.safe_load(f)
        self.assertIn("k", expected)  # gamma is left to the core default
        for key, value in expected.items():
            self.assertEqual(rospy.get_param("/dhrta/allocation/" + key), value, key)

    # -- the whole DHRTA ------------------------------------------------------
    def test_goal_allocation_forced_by_capabilities(self):
        robots, goals = mission()
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals))
        self.assertTrue(res.success, res.message)
        self.assertEqual([a.robot for a in res.allocations], ["auv1", "auv2", "auv3"])
        lists = {a.robot: list(a.goals) for a in res.allocations}
        self.assertEqual(lists["auv1"], ["s1", "s2", "s3"])
        self.assertEqual(lists["auv2"], ["m1", "m2", "m3"])
        self.assertEqual(lists["auv3"], ["i1", "i2"])
        # every capable goal allocated exactly once; the impossible one reported with its reason
        allocated = sorted(g for a in res.allocations for g in a.goals)
        self.assertEqual(allocated, sorted(g.name for g in goals if g.name != "x1"))
        self.assertEqual([u.goal for u in res.unallocated], ["x1"])
        self.assertIn("magnetometer", res.unallocated[0].reason)
        # makespans: 30 m at 1 m/s + 3 x 5 s; 20 m + 2 x 5 s
        ms = {a.robot: a.makespan for a in res.allocations}
        self.assertAlmostEqual(ms["auv1"], 45.0, places=6)
        self.assertAlmostEqual(ms["auv2"], 45.0, places=6)
        self.assertAlmostEqual(ms["auv3"], 30.0, places=6)
        self.assertAlmostEqual({a.robot: a.travel for a in res.allocations}["auv1"], 30.0, places=6)
        self.assertAlmostEqual(res.makespan, 45.0, places=6)
        self.assertLessEqual(res.makespan, res.makespan_before_improvement + 1e-9)
        # RD part: one region per cluster, each robot in the region of its goals, closest goal first
        self.assertEqual(len(res.goal_region), len(goals))
        region = dict(zip((g.name for g in goals), res.goal_region))
        by_robot = {a.robot: a for a in res.allocations}
        self.assertEqual(by_robot["auv1"].region, region["s1"])
        self.assertEqual(by_robot["auv2"].region, region["m1"])
        self.assertEqual(by_robot["auv3"].region, region["i1"])
        self.assertEqual(by_robot["auv1"].first_goal, "s1")
        self.assertEqual(by_robot["auv2"].first_goal, "m1")
        self.assertEqual(by_robot["auv3"].first_goal, "i1")
        self.assertEqual(len(res.regions), 3)

    def test_robots_distribution(self):
        robots, goals = mission()
        res = self.rd(RobotsDistributionRequest(robots=robots, goals=goals))
        self.assertTrue(res.success, res.message)
        names = [g.name for g in goals]
        region = dict(zip(names, res.goal_region))
        clusters = [["s1", "s2", "s3"], ["m1", "m2", "m3"], ["i1", "i2", "x1"]]
        for c in clusters:
            self.assertEqual({region[g] for g in c}, {region[c[0]]}, "cluster %s split" % c)
        self.assertEqual(len({region[c[0]] for c in clusters}), 3)
        self.assertEqual(list(res.robot_region), [region["s1"], region["m1"], region["i1"]])
        self.assertEqual(list(res.first_goal), ["s1", "m1", "i1"])
        self.assertEqual(len(res.regions), 3)
        for reg in res.regions:
            members = [g for g in goals if g.name in reg.goals]
            self.assertEqual(sorted(reg.goals), sorted(n for n in names if region[n] == reg.id))
            # k-means: a region's centroid is the mean of its goals
            self.assertAlmostEqual(reg.centroid.x, sum(g.position.x for g in members) / len(members), places=6)
            self.assertAlmostEqual(reg.centroid.y, sum(g.position.y for g in members) / len(members), places=6)
            self.assertEqual(len(reg.weights), 3)
        image_region = [r for r in res.regions if r.id == region["i1"]][0]
        self.assertEqual(list(image_region.weights), [0, 0, 2])  # x1 counts for nobody
        self.assertEqual(image_region.robot, "auv3")

    # -- a mission's own gamma and per-robot travel -------------------------
    def test_mission_gamma_reaches_the_node(self):
        robots = [robot("auv1", ["survey"], 0, 0), robot("auv2", ["survey"], 50, 0)]
        goals = [goal("done", "survey", 5, 0), goal("g", "survey", 10, 0, duration=0.0)]
        state = [RobotAllocationState(robot="auv1", position=Point(0, 0, 0), makespan=100.0, travel=60.0,
                                      goals=["done"])]
        # the node's gamma gives g to auv2 (see test_goal_allocation_from_initial_state);
        # gamma 0 (distance only) gives it to the nearer auv1
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, initial_state=state,
                                            use_gamma=True, gamma=0.0))
        self.assertTrue(res.success, res.message)
        self.assertEqual({a.robot: list(a.goals) for a in res.allocations}, {"auv1": ["done", "g"], "auv2": []})
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, use_gamma=True, gamma=1.5))
        self.assertFalse(res.success)
        self.assertIn("gamma", res.message)

    def test_per_robot_travel_times_narrow_the_capable_robots(self):
        robots = [robot("auv1", ["survey"], 0, 0, waypoint="a"), robot("auv2", ["survey"], 0, 0, waypoint="b")]
        goals = [Goal(name="g", type="task", waypoint="c", position=Point(1, 0, 0), capability="survey",
                      duration=1.0)]
        names = ["a", "b", "c"]
        # auv1 is next to c but cannot get there; auv2 takes 30 s
        t1 = [0, -1, -1, -1, 0, -1, -1, -1, 0]
        t2 = [0, -1, -1, -1, 0, 30, -1, 30, 0]
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals,
                                            distances=WaypointDistances(names=names, metres=[]),
                                            robot_travel=[RobotTravel(robot="auv1", seconds=t1),
                                                          RobotTravel(robot="auv2", seconds=t2)]))
        self.assertTrue(res.success, res.message)
        self.assertEqual({a.robot: list(a.goals) for a in res.allocations}, {"auv1": [], "auv2": ["g"]})
        self.assertAlmostEqual(res.makespan, 31.0, places=6)

    # -- one model: the service and dhrta_allocate agree ------------------------
    def test_mission_allocates_as_the_offline_tool_does(self):
        from dhrta.alloc.allocator import run_allocator
        from dhrta.alloc.mission_input import mission_allocation_input
        from dhrta.alloc.request_ros import goal_allocation_fields
        from dhrta.alloc.resources import domain_data_model
        from dhrta.mission.model import load_mission
        from dhrta.mission.pddl import TravelMatrix, euclidean_matrix
        from dhrta.pddl import read_domain
        root = os.path.dirname(roslib.packages.get_pkg_dir(PKG))
        mission = load_mission(os.path.join(root, "pddl", "missions", "default.yaml"))
        base = euclidean_matrix(mission)
        matrices = {}
        for k, v in enumerate(mission.vehicles):  # per-vehicle paths: each a little longer
            matrices[v.name] = TravelMatrix(base.names, [[None if x is None else x * (1.0 + 0.1 * k)
                                                          for x in row] for row in base.lengths])
        data = domain_data_model(read_domain(os.path.join(root, "pddl", "dhrta_auv.pddl")))
        mdict = mission_allocation_input(mission, matrices, data)
        self.assertTrue(mdict["surface_points"] and any(g.get("data") for g in mdict["goals"]))
        offline = run_allocator(mdict)
        fields = goal_allocation_fields(mdict)
        self.assertTrue(all(r.data_capacity > 0 for r in fields["robots"]))
        self.assertEqual(len(fields["robot_travel"]), len(mission.vehicles))
        self.assertTrue(fields["use_gamma"])
        res = self.ga(GoalAllocationRequest(initial_state=[], **fields))
        self.assertTrue(res.success, res.message)
        online = {a.robot: list(a.goals) for a in res.allocations}
        self.assertEqual(online, {r: a.goals for r, a in offline.robots.items()})
        for a in res.allocations:
            self.assertAlmostEqual(a.makespan, offline.robots[a.robot].makespan, places=6)
        self.assertAlmostEqual(res.makespan, offline.estimated_makespan, places=6)

    # -- GA only, from a given state (reallocation) ---------------------------
    def test_goal_allocation_from_initial_state(self):
        robots = [robot("auv1", ["survey"], 0, 0), robot("auv2", ["survey"], 50, 0)]
        goals = [goal("done", "survey", 5, 0), goal("g", "survey", 10, 0, duration=0.0)]
        # auv1 is 10 m from g but has worked 100 s; auv2 is 40 m away and fresh:
        # cost auv1 = 0.45*100 + 0.55*10 = 50.5 > cost auv2 = 0.55*40 = 22
        state = [RobotAllocationState(robot="auv1", position=Point(0, 0, 0), makespan=100.0, travel=60.0,
                                      goals=["done"])]
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, initial_state=state))
        self.assertTrue(res.success, res.message)
        lists = {a.robot: list(a.goals) for a in res.allocations}
        self.assertEqual(lists, {"auv1": ["done"], "auv2": ["g"]})
        ms = {a.robot: a.makespan for a in res.allocations}
        self.assertAlmostEqual(ms["auv1"], 100.0, places=6)
        self.assertAlmostEqual(ms["auv2"], 40.0, places=6)
        self.assertAlmostEqual(res.makespan, 100.0, places=6)
        self.assertEqual(list(res.goal_region), [-1, -1])
        self.assertEqual(res.unallocated, [])
        # without the accumulated makespan the nearer robot wins
        state[0].makespan = 0.0
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, initial_state=state))
        self.assertTrue(res.success, res.message)
        self.assertEqual({a.robot: list(a.goals) for a in res.allocations}, {"auv1": ["done", "g"], "auv2": []})

    def test_distance_matrix_is_the_travel_function(self):
        robots = [robot("auv1", ["survey"], 0, 0, waypoint="a"), robot("auv2", ["survey"], 50, 0, waypoint="b")]
        goals = [goal("g", "survey", 10, 0)]
        state = [RobotAllocationState(robot=r.name, position=r.start, waypoint=r.start_waypoint) for r in robots]
        # Euclidean: auv1 is closer
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, initial_state=state))
        self.assertTrue(res.success, res.message)
        self.assertEqual([list(a.goals) for a in res.allocations], [["g"], []])
        # the matrix says a -> g is a 500 m detour (an obstacle) and b -> g 45 m
        matrix = WaypointDistances(names=["a", "b", "wp_g"], metres=[0, 60, 500, 60, 0, 45, 500, 45, 0])
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, distances=matrix, initial_state=state))
        self.assertTrue(res.success, res.message)
        self.assertEqual([list(a.goals) for a in res.allocations], [[], ["g"]])
        self.assertAlmostEqual(res.allocations[1].makespan, 45.0 + DURATION, places=6)
        # unreachable for auv2 (-1) and 500 m for auv1: auv1 again
        matrix.metres = [0, 60, 500, 60, 0, -1, 500, -1, 0]
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, distances=matrix, initial_state=state))
        self.assertTrue(res.success, res.message)
        self.assertEqual([list(a.goals) for a in res.allocations], [["g"], []])

    # -- bad input -------------------------------------------------------------
    def assert_rejected(self, robots, goals, item, **extra):
        for name, call, req in (("goal_allocation", self.ga, GoalAllocationRequest),
                                ("robots_distribution", self.rd, RobotsDistributionRequest)):
            res = call(req(robots=robots, goals=goals, **extra))
            self.assertFalse(res.success, "%s accepted bad input (%s)" % (name, item))
            self.assertIn(item, res.message, "%s: message does not name %r" % (name, item))

    def test_duplicate_robot_names(self):
        robots, goals = mission()
        robots[2].name = "auv1"
        self.assert_rejected(robots, goals, "auv1")

    def test_nan_coordinate(self):
        robots, goals = mission()
        goals[4].position.y = float("nan")
        self.assert_rejected(robots, goals, "m3")
        robots, goals = mission()
        robots[1].start.x = float("inf")
        self.assert_rejected(robots, goals, "auv2")

    def test_zero_and_negative_speed(self):
        robots, goals = mission()
        robots[1].speed = 0.0
        self.assert_rejected(robots, goals, "auv2")
        robots[1].speed = -1.0
        self.assert_rejected(robots, goals, "auv2")

    def test_robot_without_capabilities(self):
        robots, goals = mission()
        robots[2].capabilities = []
        self.assert_rejected(robots, goals, "auv3")

    def test_names_that_are_not_pddl_identifiers(self):
        robots, goals = mission()
        robots[1].name = "bad name;rm"
        self.assert_rejected(robots, goals, "'bad name;rm' is not a valid PDDL identifier")
        robots, goals = mission()
        goals[0].name = "1st"
        self.assert_rejected(robots, goals, "goals[0].name '1st'")
        robots, goals = mission()
        robots[0].capabilities = ["take image"]
        self.assert_rejected(robots, goals, "capabilities[0] 'take image'")

    def test_duplicate_objects(self):
        robots, goals = mission()
        robots[0].capabilities = ["survey", "survey"]
        self.assert_rejected(robots, goals, "duplicate capability 'survey'")
        robots, goals = mission()
        goals[1].waypoint = robots[2].name
        self.assert_rejected(robots, goals, "robot 'auv3' (robots[2]): duplicate object")
        robots, goals = mission()
        docks = [RechargePoint(name="dock", position=Point(0, 0, 0), rate=1.0)] * 2
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals, recharge_points=docks))
        self.assertFalse(res.success)
        self.assertIn("recharge_points[1].name: duplicate recharge point name 'dock'", res.message)

    def test_empty_goal_set(self):
        robots, _ = mission()
        self.assert_rejected(robots, [], "goal")

    def test_distance_matrix_of_wrong_size(self):
        robots, goals = mission()
        matrix = WaypointDistances(names=[g.waypoint for g in goals], metres=[0.0] * 10)
        self.assert_rejected(robots, goals, "distance matrix", distances=matrix)

    def test_bad_initial_state(self):
        robots, goals = mission()
        res = self.ga(GoalAllocationRequest(robots=robots, goals=goals,
                                            initial_state=[RobotAllocationState(robot="ghost")]))
        self.assertFalse(res.success)
        self.assertIn("ghost", res.message)

    def test_service_still_answers_after_bad_input(self):
        robots, goals = mission()
        robots[0].speed = float("nan")
        self.assertFalse(self.ga(GoalAllocationRequest(robots=robots, goals=goals)).success)
        robots, goals = mission()
        self.assertTrue(self.ga(GoalAllocationRequest(robots=robots, goals=goals)).success)

    # -- bad configuration -----------------------------------------------------
    def run_server(self, name, *params):
        """Start the node binary with private parameters (a fresh name each time:
        `_p:=v` leaves its value on the master) and wait for it to exit."""
        exe = roslib.packages.find_node(PKG, "allocation_server")
        self.assertTrue(exe, "allocation_server executable not found")
        return subprocess.run([exe[0], "__name:=" + name, "__ns:=/bad"] + list(params),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=dict(os.environ),
                              timeout=60, universal_newlines=True)

    def test_gamma_out_of_range_is_fatal(self):
        proc = self.run_server("gamma_server", "_gamma:=1.5")
        self.assertNotEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("/bad/gamma_server/gamma = 1.5 is outside [0, 1]", proc.stdout)
        self.assertIn("FATAL", proc.stdout)

    def test_negative_k_and_budget_are_fatal(self):
        proc = self.run_server("k_server", "_k:=-2")
        self.assertNotEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("k = -2", proc.stdout)
        proc = self.run_server("budget_server", "_improve_time_budget_s:=-1.0")
        self.assertNotEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("improve_time_budget_s = -1", proc.stdout)

    def test_wrong_parameter_type_is_fatal(self):
        proc = self.run_server("type_server", "_gamma:=high")
        self.assertNotEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("gamma must be a number", proc.stdout)


if __name__ == "__main__":
    rostest.rosrun(PKG, "allocation_services", AllocationServicesTest)
