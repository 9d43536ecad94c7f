<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pdsac_actor</name>
  <version>0.1.0</version>
  <description>PDSAC actor: runs episodes against its own sim on its own ROS domain and sends experience to the learner; the navigator flies an exported policy in real time.</description>
  <maintainer email="maintainers@hydrone-pdsac.org">Hydrone PDSAC maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>hydrone_msgs</exec_depend>
  <exec_depend>hydrone_sim</exec_depend>
  <exec_depend>pdsac_learner</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-onnxruntime-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
