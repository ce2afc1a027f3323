<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>airdata_estimator</name>
  <version>0.1.0</version>
  <description>Moving-horizon estimator (CasADi) of wind, airspeed, angle of attack, sideslip, lift coefficients and pitot scale, its EKF baseline, offline tools and the ROS 2 node.</description>
  <maintainer email="maintainers@airdata.example.org">airdata maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>airdata_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>casadi-pip</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- rosbags, pyulog and pymavlink (the log importers, imported only when used) are not
       declared: rosdistro's rosdep/python.yaml as read (commit 000730dc) has no key for them,
       and a key rosdep cannot resolve fails the whole install.
       pip install rosbags pyulog pymavlink (requirements.txt pins them) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
