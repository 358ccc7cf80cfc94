<!-- The DHRTA allocation services (Carreno et al., ICAPS 2020):
       /$(arg ns)/robots_distribution  (dhrta_msgs/RobotsDistribution)
       /$(arg ns)/goal_allocation      (dhrta_msgs/GoalAllocation)
     Parameters: $(arg config) into /$(arg ns)/allocation/ (private). -->
<launch>
  <arg name="ns" default="dhrta"/>
  <arg name="config" default="$(find dhrta)/config/allocation.yaml"/>
  <arg name="required" default="true"/>

  <group ns="$(arg ns)">
    <node pkg="dhrta" type="allocation_server" name="allocation" output="screen" required="$(arg required)">
      <rosparam command="load" file="$(arg config)"/>
    </node>
  </group>
</launch>
