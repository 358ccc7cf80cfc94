<?xml version="1.0"?>
<package format="3">
  <name>dhrta_pddl</name>
  <version>0.1.0</version>
  <description>The dhrta_auv PDDL2.1 domain (dhrta_auv.pddl), the example
    missions (missions/*.yaml) and problems (examples/): data only, found as
    $(find dhrta_pddl)/dhrta_auv.pddl from a devel or an install space.</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
