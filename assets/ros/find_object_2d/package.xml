<?xml version="1.0"?>
<!-- Embody's own subset of find_object_2d, written from the upstream definitions (md5sums checked in robot/tests). -->
<package format="2">
  <name>find_object_2d</name>
  <version>0.0.0</version>
  <description>Embody's subset of find_object_2d.</description>
  <maintainer email="embody@example.org">Embody</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
