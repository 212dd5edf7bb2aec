# pare_learned: PARE-Net in LibTorch (PRIVATE). No Qt, no VTK; public headers name no torch type.
file(GLOB_RECURSE pare_learned_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE pare_learned_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
                                                         ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
add_library(pare_learned STATIC ${pare_learned_sources} ${pare_learned_headers})
pare_set_target_defaults(pare_learned)
target_include_directories(pare_learned PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pare_learned PUBLIC pare_core PRIVATE ${TORCH_LIBRARIES} OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
set_target_properties(pare_learned PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The reference k-NN replay must round exactly like the reference (no fused multiply-add).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/preprocessing.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
