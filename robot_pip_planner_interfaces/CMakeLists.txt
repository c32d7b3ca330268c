cmake_minimum_required(VERSION 3.21)
project(robot_pip_planner_interfaces C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Move.msg"
  "msg/Step.msg"
  "msg/ArmState.msg"
  "msg/MoveCommand.msg"
  "msg/ScheduleCommand.msg"
  "msg/CommandStatus.msg"
  "srv/PlanPath.srv"
  "srv/GetPip.srv"
  "action/ExecutePlan.action"
  DEPENDENCIES std_msgs trajectory_msgs action_msgs
)

ament_export_dependencies(rosidl_default_runtime)

# Some binary distributions of ROS 2 (the PyPI wheels of Jazzy among them) export
# imported targets whose INTERFACE_INCLUDE_DIRECTORIES name directories of the machine
# that built them; CMake's generate step then fails with "includes non-existent path".
# At the end of configuration, drop such entries (generator expressions are kept).
# On a regular ROS install every directory exists and this changes nothing.
function(_rpp_drop_missing_include_dirs)
  get_property(_targets DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_dirs)
      set(_kept "")
      set(_dropped FALSE)
      foreach(_dir IN LISTS _dirs)
        if(_dir MATCHES "\\$<" OR EXISTS "${_dir}")
          list(APPEND _kept "${_dir}")
        else()
          set(_dropped TRUE)
        endif()
      endforeach()
      if(_dropped)
        set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
      endif()
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" CALL _rpp_drop_missing_include_dirs)

ament_package()
