cmake_minimum_required(VERSION 3.11)
project(ice_ridge_dem)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

set(RIDGE_ROS_COMPONENTS roscpp roslib rosbag std_msgs geometry_msgs visualization_msgs tf2_ros rosgraph_msgs std_srvs
    dynamic_reconfigure actionlib actionlib_msgs diagnostic_updater diagnostic_msgs)
find_package(catkin REQUIRED COMPONENTS ${RIDGE_ROS_COMPONENTS} message_generation)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)

add_message_files(FILES IndenterForce.msg BondState.msg SimStatus.msg)
add_service_files(FILES SetBondParams.srv GetBondParams.srv StartPunch.srv Step.srv GetPhysicsProperties.srv)
add_action_files(FILES Punch.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)
generate_dynamic_reconfigure_options(cfg/RidgeSim.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ridge_engine ridge_config
  CATKIN_DEPENDS message_runtime ${RIDGE_ROS_COMPONENTS}
)

# ---------------------------------------------------------------------------------------------
# Engine library: Eigen and the standard library only. A ROS include in it fails the build.
file(GLOB ENGINE_SOURCES CONFIGURE_DEPENDS src/engine/*.cpp)
file(GLOB ENGINE_HEADERS CONFIGURE_DEPENDS include/ice_ridge_dem/engine/*.h)
foreach(engine_file ${ENGINE_SOURCES} ${ENGINE_HEADERS})
  file(STRINGS ${engine_file} ros_includes
       REGEX "#include *[<\"](ros|roscpp|tf2|tf2_ros|std_msgs|geometry_msgs|visualization_msgs|sensor_msgs|rosbag|yaml-cpp)/")
  if(ros_includes)
    message(FATAL_ERROR "The engine library must not include ROS or yaml-cpp: ${engine_file}: ${ros_includes}")
  endif()
endforeach()

add_library(ridge_engine ${ENGINE_SOURCES})
target_include_directories(ridge_engine PUBLIC include)
target_link_libraries(ridge_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# sqrt inlines as one instruction when it need not set errno; no result changes.
target_compile_options(ridge_engine PRIVATE -fno-math-errno)
# The engine (above all the SIMD kernels) runs on the host's full vector width when
# RIDGE_NATIVE_KERNEL is on: scripts/lib.bash turns it on, since the scripts build on the machine
# that runs. It is off by default, so that an install built elsewhere (catkin_make install, a
# package) runs on any x86-64; the two pair kernels, most of a step, are then compiled three
# times and picked at load time (pair_bond_kernel.cpp): the paper punch runs at 0.96 of the
# native build's speed instead of 0.46. No fused multiply-adds anywhere the engine's code compiles, its inline laws in the
# tests and tools included (PUBLIC): every SIMD lane rounds as scalar code does, whatever the
# thread count, and results are the same with the option on or off (checked: the paper keel's
# force.csv is byte-identical).
option(RIDGE_NATIVE_KERNEL "Compile the engine for this machine's vector unit (scripts/lib.bash: ON)" OFF)
target_compile_options(ridge_engine PUBLIC -ffp-contract=off)
if(RIDGE_NATIVE_KERNEL)
  target_compile_options(ridge_engine PRIVATE -march=native)
  target_compile_definitions(ridge_engine PRIVATE RIDGE_NATIVE_KERNEL)  # no run-time clones (pair_bond_kernel.cpp)
  # GCC keeps to 256-bit vectors on AVX-512 hosts unless asked; the pair kernels gain from 512
  # (whole-process medians of the paper punch's first 0.2 m over 8 and 12 interleaved pairs:
  # 0.973 and 0.979 of the time, the same force.csv to the byte). No effect without AVX-512;
  # x86 compilers only.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mprefer-vector-width=512 RIDGE_HAS_VECTOR_WIDTH_FLAG)
  if(RIDGE_HAS_VECTOR_WIDTH_FLAG)
    set_source_files_properties(src/engine/pair_bond_kernel.cpp PROPERTIES COMPILE_OPTIONS -mprefer-vector-width=512)
  endif()
endif()

# Configuration loader: the only place that reads YAML.
file(GLOB CONFIG_SOURCES CONFIGURE_DEPENDS src/config/*.cpp)
add_library(ridge_config ${CONFIG_SOURCES})
target_link_libraries(ridge_config PUBLIC ridge_engine yaml-cpp)

# Headless CLI: its commands in a library (the tests call the pure parts), main() apart.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
add_library(ridge_cli STATIC ${CLI_SOURCES})
target_include_directories(ridge_cli PUBLIC src/cli)
target_link_libraries(ridge_cli PUBLIC ridge_config nlohmann_json::nlohmann_json)
add_executable(ridge_dem src/cli/main.cpp)
target_link_libraries(ridge_dem ridge_cli)
set_target_properties(ridge_dem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# ROS node: a thin layer over the engine (the only targets that include ROS). Its conversions,
# phase machine and options are a library of their own, tested without a master (test/node).
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
add_library(ridge_node_core STATIC src/node/conversions.cpp src/node/markers.cpp src/node/phase_machine.cpp
  src/node/node_options.cpp src/node/node_checkpoint.cpp src/node/section.cpp src/node/run_driver.cpp)
target_include_directories(ridge_node_core PUBLIC src/node)
target_link_libraries(ridge_node_core PUBLIC ridge_config ridge_cli ${catkin_LIBRARIES})  # ridge_cli: the VTK series
add_dependencies(ridge_node_core ${PROJECT_NAME}_generate_messages_cpp)
add_executable(ridge_sim_node src/node/ridge_sim_node.cpp src/node/sim_node.cpp src/node/bag_recorder.cpp
  src/node/master_watch.cpp)
target_link_libraries(ridge_sim_node ridge_node_core)
add_dependencies(ridge_sim_node ${PROJECT_NAME}_gencfg)

# The tools a user of the package runs (rosrun ice_ridge_dem NAME). The other executables in
# scripts/ work on the source checkout itself (they build it, test it, survey its binary, make a
# fresh chroot of it) and have no meaning in an install space: they are not installed.
catkin_install_python(PROGRAMS scripts/force_plot scripts/force_controller scripts/punch_goal scripts/drive_figures
  scripts/study_figures scripts/plot_scene.py scripts/time_step_study.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/paraview_picture.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})  # runs under pvbatch
#catkin_lint: ignore uninstalled_script

install(TARGETS ridge_engine ridge_config ridge_dem ridge_sim_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config examples launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  set(RIDGE_TEST_DEFS
      RIDGE_DEM_BINARY="$<TARGET_FILE:ridge_dem>"
      RIDGE_ENGINE_LIBRARY="$<TARGET_FILE:ridge_engine>"
      $<$<BOOL:${RIDGE_NATIVE_KERNEL}>:RIDGE_NATIVE_KERNEL>
      RIDGE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      RIDGE_EXAMPLES="${CMAKE_CURRENT_SOURCE_DIR}/examples"
      RIDGE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  # test/unit: the engine, the config and the CLI's library in process; no test there starts
  # ridge_dem (test_support.cpp still names it, hence the same definitions). test/cli: end to end,
  # the built ridge_dem run as a user runs it (test_support: runRidgeDem, runCli, runBinary).
  file(GLOB UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  file(GLOB CLI_TESTS CONFIGURE_DEPENDS test/cli/test_*.cpp)
  foreach(test_source ${UNIT_TESTS} ${CLI_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source} test/support/test_support.cpp)
    target_link_libraries(${test_name} ridge_cli gtest_main)
    target_include_directories(${test_name} PRIVATE test/support)
    target_compile_definitions(${test_name} PRIVATE ${RIDGE_TEST_DEFS})
  endforeach()
  foreach(test_source ${CLI_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_dependencies(${test_name} ridge_dem)
  endforeach()
  foreach(test_name test_phase_machine test_conversions test_node_checkpoint test_run_driver)
    catkin_add_gtest(${test_name} test/node/${test_name}.cpp)
    target_link_libraries(${test_name} ridge_node_core ridge_cli gtest_main)
    target_compile_definitions(${test_name} PRIVATE RIDGE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
                               RIDGE_DOCS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/docs"
                               RIDGE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  endforeach()
  find_package(rostest REQUIRED)
  add_rostest(test/ros/node.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/record.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/faults.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/master_restart.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/readme.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/side_by_side.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/checkpoint.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/structure.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/drive.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/force_control.test DEPENDENCIES ridge_sim_node)
  add_rostest(test/ros/slabs.test DEPENDENCIES ridge_sim_node)
endif()
