# pare_core: clouds, IO, geometry, classical engines, metrics. Eigen PUBLIC, PCL PRIVATE.
# No Qt, no VTK, no torch.
file(GLOB_RECURSE pare_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE pare_core_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp)

add_library(pare_core STATIC ${pare_core_sources} ${pare_core_headers})
pare_set_target_defaults(pare_core)
target_include_directories(pare_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pare_core PUBLIC Eigen3::Eigen
                                PRIVATE OpenMP::OpenMP_CXX ${PCL_LIBRARIES})
target_include_directories(pare_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(pare_core PRIVATE ${PCL_DEFINITIONS})
set_target_properties(pare_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
