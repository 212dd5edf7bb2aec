# Executables: wiring only.
file(GLOB pare_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp
                                             ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.hpp)
add_executable(pare ${pare_cli_sources})
pare_set_target_defaults(pare)
target_link_libraries(pare PRIVATE pare_core pare_sim)
target_compile_definitions(pare PRIVATE PARE_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
if(PARE_WITH_TORCH AND EXISTS ${PROJECT_SOURCE_DIR}/core/learned/src/parenet_engine.cpp)
  target_link_libraries(pare PRIVATE pare_learned)
  target_compile_definitions(pare PRIVATE PARE_WITH_TORCH=1)
endif()

if(PARE_BUILD_GUI)
  file(GLOB workbench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/workbench/*.cpp
                                                ${CMAKE_CURRENT_SOURCE_DIR}/workbench/*.hpp)
  add_executable(pare-workbench ${workbench_sources})
  pare_set_target_defaults(pare-workbench)
  set_target_properties(pare-workbench PROPERTIES AUTOMOC ON)
  target_link_libraries(pare-workbench PRIVATE pare_widgets)
  target_compile_definitions(pare-workbench PRIVATE
    PARE_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
endif()

install(TARGETS pare RUNTIME DESTINATION bin)
if(PARE_BUILD_GUI)
  install(TARGETS pare-workbench RUNTIME DESTINATION bin)
endif()
