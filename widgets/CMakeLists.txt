# pare_widgets: Qt 6 Widgets + VTK views, panels and the worker thread. Never includes torch and
# never does geometry maths itself (that is pare_core's job). PARE-Net comes from pare_learned
# through its torch-free header; torch stays PRIVATE to pare_learned.
file(GLOB_RECURSE pare_widgets_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)

add_library(pare_widgets STATIC ${pare_widgets_sources})
pare_set_target_defaults(pare_widgets)
set_target_properties(pare_widgets PROPERTIES AUTOMOC ON)
target_include_directories(pare_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pare_widgets PUBLIC pare_core pare_learned Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL
                                   PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore
                                           VTK::RenderingOpenGL2 VTK::InteractionStyle
                                           VTK::RenderingAnnotation VTK::RenderingFreeType VTK::FiltersSources
                                           VTK::ChartsCore VTK::RenderingContext2D
                                           VTK::RenderingContextOpenGL2)
vtk_module_autoinit(TARGETS pare_widgets MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle
                                               VTK::RenderingFreeType VTK::RenderingContextOpenGL2)
# Where the bundled model is found in a build tree (installed: <prefix>/share/pare-workbench).
target_compile_definitions(pare_widgets PRIVATE
  PARE_SOURCE_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
