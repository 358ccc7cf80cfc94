<!-- One AUV's mission stack, everything in the group namespace /$(arg auv)/:
       knowledge_base, problem_interface, planner_interface, parsing_interface,
       plan_dispatcher (dhrta.rosplan, ROSPlan-style) and action_executor (auv_sim).
     Parameters are private to each node, so they resolve inside the group; every
     AUV writes its files to $(arg data_dir)/$(arg auv)/. Included once per AUV by
     mission.launch (through the file fleet_launch writes); run it by hand with
       roslaunch dhrta_bringup auv.launch auv:=auv1 mission:=FILE
     Across machines: machine:=NAME machine_address:=HOST env_loader:=SCRIPT declares
     a <machine> and runs the nodes there; machine:="" (default) runs them locally. -->
<launch>
  <arg name="auv"/>
  <arg name="mission"/>
  <arg name="domain" default="$(find dhrta_pddl)/dhrta_auv.pddl"/>
  <arg name="data_dir" default="/tmp/dhrta_mission"/>
  <arg name="planner" default="kairos-fast"/>
  <arg name="timeout" default="30.0"/>
  <!-- simulated seconds per wall second: bounds the executor's waits -->
  <arg name="speed_factor" default="1.0"/>
  <!-- plan seconds per ROS-clock second for the KB and dispatcher: 1 with /use_sim_time
       (the ROS clock is the simulator's), the speed factor without it -->
  <arg name="clock_factor" default="1.0"/>
  <!-- the dispatcher fails an action overrunning factor * duration + 60 plan s (0 = off) -->
  <arg name="action_timeout_factor" default="3.0"/>
  <arg name="respawn" default="true"/>
  <arg name="output" default="log"/>
  <arg name="machine" default=""/>
  <arg name="machine_address" default="localhost"/>
  <arg name="env_loader" default=""/>
  <arg name="machine_user" default=""/>

  <machine if="$(eval machine != '')" name="$(arg machine)" address="$(arg machine_address)"
           env-loader="$(arg env_loader)" user="$(arg machine_user)"/>

  <group ns="$(arg auv)">
    <node pkg="dhrta" type="knowledge_base" name="knowledge_base" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="domain_path" value="$(arg domain)"/>
      <param name="speed_factor" value="$(arg clock_factor)"/>
      <!-- its state is kept there after every change and restored on a respawn -->
      <param name="data_path" value="$(arg data_dir)/$(arg auv)"/>
    </node>
    <node pkg="dhrta" type="problem_interface" name="problem_interface" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="data_path" value="$(arg data_dir)/$(arg auv)"/>
    </node>
    <node pkg="dhrta" type="planner_interface" name="planner_interface" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="domain_path" value="$(arg domain)"/>
      <param name="data_path" value="$(arg data_dir)/$(arg auv)"/>
      <param name="planner" value="$(arg planner)"/>
      <param name="timeout" value="$(arg timeout)"/>
    </node>
    <node pkg="dhrta" type="parsing_interface" name="parsing_interface" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="domain_path" value="$(arg domain)"/>
      <param name="data_path" value="$(arg data_dir)/$(arg auv)"/>
    </node>
    <node pkg="dhrta" type="plan_dispatcher" name="plan_dispatcher" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="domain_path" value="$(arg domain)"/>
      <param name="speed_factor" value="$(arg clock_factor)"/>
      <param name="action_timeout_factor" value="$(arg action_timeout_factor)"/>
    </node>
    <node pkg="dhrta" type="action_executor" name="action_executor" machine="$(arg machine)"
          respawn="$(arg respawn)" output="$(arg output)">
      <param name="mission" value="$(arg mission)"/>
      <param name="robot" value="$(arg auv)"/>
      <param name="speed_factor" value="$(arg speed_factor)"/>
      <!-- respawned after a crash, it reports the action it was running failed -->
      <param name="running_file" value="$(arg data_dir)/$(arg auv)/executor_running.json"/>
    </node>
  </group>
</launch>
