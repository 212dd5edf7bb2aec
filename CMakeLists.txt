cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's MPI target (pulled in through PCL's config) needs it.
project(pare_workbench VERSION 0.1.0 LANGUAGES C CXX)

option(PARE_BUILD_TESTS "Build the Qt Test suite" ON)
option(PARE_BUILD_GUI "Build pare_widgets and pare-workbench" ON)
option(PARE_WITH_TORCH "Build pare_learned (PARE-Net, LibTorch)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PareDefaults)

# We only use Qt6:: target names; versionless Qt:: targets would clash with the Qt 5 ones that
# VTK's Qt module (pulled in by PCL's config) defines.
set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)
set(QT_NO_CREATE_VERSIONLESS_FUNCTIONS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # header-only, PRIVATE to pare_core

if(PARE_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore
               RenderingOpenGL2 InteractionStyle RenderingAnnotation RenderingFreeType FiltersSources
               ChartsCore RenderingContext2D RenderingContextOpenGL2)
else()
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
endif()

# After Qt 6: PCL's config re-finds VTK with its Qt 5 module; we strip that right away.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features filters registration)
pare_strip_pcl_qt5()

if(PARE_BUILD_GUI AND NOT PARE_WITH_TORCH)
  message(FATAL_ERROR "PARE_BUILD_GUI needs PARE_WITH_TORCH: the workbench runs PARE-Net")
endif()
if(PARE_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

add_subdirectory(core)
if(PARE_WITH_TORCH)
  add_subdirectory(core/learned)
endif()
if(PARE_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
add_subdirectory(packaging)

if(PARE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
