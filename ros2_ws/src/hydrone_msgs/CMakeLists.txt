cmake_minimum_required(VERSION 3.10)
project(hydrone_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TransitionBatch.msg"
  "msg/PolicyWeights.msg"
  "msg/EpisodeStats.msg"
  "msg/SimStatus.msg"
  "msg/CommandBatch.msg"
  "msg/StateBatch.msg"
  "srv/ResetSim.srv"
  "action/NavigateToPoint.action"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs action_msgs
)

# The pip wheels of ROS 2 Jazzy record the include directory of the machine that built them
# (/opt/python/cp311-cp311/include/python3.11) in their exported CMake targets, so CMake's
# generate step fails with "non-existent path". Drop include directories that do not exist
# from every imported target; on a normal ROS install every path exists and nothing changes.
# An action pulls in action_msgs, unique_identifier_msgs and builtin_interfaces, whose targets
# are imported into this directory too, so the same pass covers them.
function(hydrone_drop_missing_include_dirs)
  get_property(_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(_dir ${ARGN})
    get_property(_sub DIRECTORY ${_dir} PROPERTY IMPORTED_TARGETS)
    list(APPEND _targets ${_sub})
  endforeach()
  foreach(_target ${_targets})
    get_target_property(_incs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_incs)
      set(_kept "")
      foreach(_inc ${_incs})
        if(_inc MATCHES "^\\$<" OR EXISTS "${_inc}")
          list(APPEND _kept "${_inc}")
        endif()
      endforeach()
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
    endif()
  endforeach()
endfunction()
hydrone_drop_missing_include_dirs()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
