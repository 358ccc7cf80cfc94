<!-- A whole multi-AUV mission:
       roslaunch dhrta_bringup mission.launch mission:=$(rospack find dhrta_pddl)/missions/small.yaml
     auv_sim (the world, /clock), navigation (/navigation/plan_path,
     /navigation/distance_matrix), the DHRTA allocation services
     (/dhrta/robots_distribution, /dhrta/goal_allocation), one auv.launch per AUV
     of the mission file (/<auv>/knowledge_base, ..., /<auv>/action_executor, included
     from the file fleet_launch writes: one launch tree) and the mission coordinator, which is required: the
     launch ends when the mission ends. Every AUV writes to $(arg data_dir)/<auv>/.
     fast:=true runs the simulator in lock-step as fast as the nodes keep up (no wall
     pacing; speed_factor unused); without it mission time runs at speed_factor x wall
     time, in lock-step too (the clock stops at each action's time and each task's end
     until the nodes have reacted), so both give the same makespans; headless:=false
     starts rviz when installed. -->
<launch>
  <arg name="mission"/>
  <!-- nodes run in ~/.ros: a relative mission path is taken relative to the shell's $PWD -->
  <arg name="mission_path" default="$(eval arg('mission') if arg('mission').startswith('/') else optenv('PWD', '.') + '/' + arg('mission'))"/>
  <arg name="headless" default="true"/>
  <arg name="rviz" default="$(eval not arg('headless'))"/>
  <arg name="rviz_config" default="$(dirname)/mission.rviz"/>
  <arg name="speed_factor" default="200.0"/>
  <arg name="fast" default="false"/>
  <!-- "" / <= 0: the mission file's planning.planner / planning.timeout -->
  <arg name="planner" default=""/>
  <arg name="timeout" default="0"/>
  <arg name="data_dir" default="/tmp/dhrta_mission"/>
  <arg name="report_dir" default="$(arg data_dir)/report"/>
  <!-- the coordinator continues an unfinished run found in data_dir and refuses to re-run a
       finished one; fresh:=true starts again (the old status and report go to data_dir/previous/) -->
  <arg name="fresh" default="false"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="domain" default="$(find dhrta_pddl)/dhrta_auv.pddl"/>
  <arg name="allocation_config" default="$(find dhrta)/config/allocation.yaml"/>
  <arg name="coordinator" default="true"/>
  <arg name="respawn" default="true"/>
  <!-- dispatchers fail an action overrunning factor * duration + slack (plan s; 0 = off).
       On by default; off under fast:=true, where simulated time races on while a
       vehicle waits for the wall clock (the executors' own wall-clock bound holds there) -->
  <arg name="action_timeout_factor" default="$(eval 0.0 if arg('fast') else 3.0)"/>
  <arg name="auv_output" default="log"/>
  <!-- sim Hz of pose_gt, battery, status and TF between events (the simulator publishes them
       at every event too: a task's end, a node's wake time). Fast mode races through
       thousands of sim s a wall s, and every Python subscriber pays per message: 0.2 there -->
  <arg name="state_rate" default="$(eval 0.2 if arg('fast') else 2.0)"/>
  <!-- a subset of the mission's vehicles, comma-separated ("" = all); per-vehicle auv.launch
       args as YAML, e.g. "{auv2: {machine: pc2, machine_address: 10.0.0.12, env_loader: /opt/env.sh}}" -->
  <arg name="vehicles" default=""/>
  <arg name="auv_args" default="{}"/>
  <!-- plan s per ROS-clock s for the KBs and dispatchers: 1 on sim time -->
  <arg name="clock_factor" default="$(eval 1.0 if arg('use_sim_time') else float(arg('speed_factor')))"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <param name="/mission_file" value="$(arg mission_path)"/>

  <node pkg="auv_sim" type="auv_sim_node" name="auv_sim" required="true">
    <param name="mission" value="$(arg mission_path)"/>
    <param name="speed_factor" value="$(arg speed_factor)"/>
    <param name="fast" value="$(arg fast)"/>
    <param name="state_rate" value="$(arg state_rate)"/>
  </node>
  <node pkg="auv_sim" type="navigation_node" name="navigation_node" ns="navigation" required="true">
    <param name="mission" value="$(arg mission_path)"/>
  </node>

  <include file="$(find dhrta)/launch/allocation.launch">
    <arg name="ns" value="dhrta"/>
    <arg name="config" value="$(arg allocation_config)"/>
  </include>

  <!-- one auv.launch per vehicle of the mission, in this same launch tree (one roslaunch,
       one process monitor): roslaunch runs fleet_launch while it reads this file, before
       any node starts; it writes $(arg data_dir)/launch/fleet.launch, included next, and
       prints the vehicle names (/mission_vehicles). A bad mission file stops the launch
       here with fleet_launch's message naming the field. -->
  <param name="/mission_vehicles" type="yaml"
         command="rosrun dhrta fleet_launch --mission '$(arg mission_path)' --auv-launch '$(dirname)/auv.launch'
                  --out '$(arg data_dir)/launch' --vehicles '$(arg vehicles)' --auv-args '$(arg auv_args)'
                  domain:='$(arg domain)' data_dir:='$(arg data_dir)' planner:='$(arg planner)'
                  timeout:='$(arg timeout)' speed_factor:='$(arg speed_factor)' clock_factor:='$(arg clock_factor)'
                  respawn:='$(arg respawn)' action_timeout_factor:='$(arg action_timeout_factor)'
                  output:='$(arg auv_output)'"/>
  <include file="$(arg data_dir)/launch/fleet.launch"/>

  <node if="$(arg coordinator)" pkg="dhrta" type="mission_coordinator" name="mission_coordinator"
        required="true" output="screen">
    <param name="mission" value="$(arg mission_path)"/>
    <param name="domain" value="$(arg domain)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="report_dir" value="$(arg report_dir)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="timeout" value="$(arg timeout)"/>
    <param name="speed_factor" value="$(arg clock_factor)"/>
    <param name="fresh" value="$(arg fresh)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
