# rsc_planning: the optional companion of the runtime that plans NeedsPlanning decisions at
# run time (include/rsc/planning.hpp, docs/runtime.md "The planning library"). A shared
# library built from the compiler's world and motion stages (FCL, OMPL, urdfdom, assimp,
# Eigen; linked privately, so a consumer needs none of their headers). Its API is std types
# and the runtime's; the version script exports rsc::planning only, so its private copy of
# the runtime and the stages never clashes with the consumer's rsc_runtime.
# Installed as component `rsc_planning`: find_package(rsc COMPONENTS planning), target
# rsc::planning. Not built with RSC_RUNTIME_ONLY (the runtime alone stays std-only).
#
# The code is compiled once (object library rsc_planning_objs) into two libraries: the
# shared rsc_planning for controllers, and the static core rsc_planning_core that
# `rsc simulate` (compiler/sim) links, so that the simulator plans through the very same
# code a controller does (docs/simulate.md). The core adds rsc/planning_core.hpp (a Planner
# over an already built scene and World; internal, not installed).
add_library(rsc_planning_objs OBJECT src/planning.cpp)
target_include_directories(rsc_planning_objs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core>)
target_link_libraries(rsc_planning_objs PUBLIC rsc_runtime rsc_motion)
target_compile_features(rsc_planning_objs PUBLIC cxx_std_20)
rsc_warnings(rsc_planning_objs)

add_library(rsc_planning_core STATIC $<TARGET_OBJECTS:rsc_planning_objs>)
target_include_directories(rsc_planning_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(rsc_planning_core PUBLIC rsc_runtime rsc_motion)

add_library(rsc_planning SHARED $<TARGET_OBJECTS:rsc_planning_objs>)
add_library(rsc::planning ALIAS rsc_planning)
target_include_directories(rsc_planning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rsc_planning PUBLIC rsc_runtime PRIVATE rsc_motion)
target_compile_features(rsc_planning PUBLIC cxx_std_20)
set(_rsc_planning_map ${CMAKE_CURRENT_SOURCE_DIR}/rsc_planning.map)
target_link_options(rsc_planning PRIVATE "LINKER:--version-script=${_rsc_planning_map}" "LINKER:--no-undefined")
set_target_properties(rsc_planning PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME planning LINK_DEPENDS ${_rsc_planning_map})
rsc_warnings(rsc_planning)

include(GNUInstallDirs)
install(TARGETS rsc_planning EXPORT rscPlanningTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT rsc_planning
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT rsc_planning
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/rsc/planning.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rsc COMPONENT rsc_planning)
install(EXPORT rscPlanningTargets NAMESPACE rsc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rsc COMPONENT rsc_planning)
