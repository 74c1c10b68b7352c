<?xml version="1.0"?>
<!-- Embody's own subset of trajectory_msgs, written from the upstream definitions (md5sums checked in robot/tests). -->
<package format="2">
  <name>trajectory_msgs</name>
  <version>0.0.0</version>
  <description>Embody's subset of trajectory_msgs.</description>
  <maintainer email="embody@example.org">Embody</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
