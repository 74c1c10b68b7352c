<?xml version="1.0"?>
<!-- Embody's own services: what `embody sim` offers beyond Baxter's interface (setting its world up). -->
<package format="2">
  <name>embody_msgs</name>
  <version>0.0.0</version>
  <description>Embody's own services for the simulated Baxter.</description>
  <maintainer email="embody@example.org">Embody</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
