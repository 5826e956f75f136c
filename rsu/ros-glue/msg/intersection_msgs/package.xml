<?xml version="1.0"?>
<package format="2">
  <name>intersection_msgs</name>
  <version>0.1.0</version>
  <description>SPaT and vehicle status of the intersection-station teaching system.</description>
  <maintainer email="maintainers@example.invalid">intersection-station</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
</package>
