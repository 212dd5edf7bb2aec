# Shared target settings: one place for the language level, warnings and visibility.

function(pare_set_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF
                                             CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # Qt's `slots`/`signals`/`emit` macros break torch headers; we use Q_SLOTS etc. everywhere.
  target_compile_definitions(${target} PUBLIC QT_NO_KEYWORDS)
endfunction()

# PCL 1.13's config links VTK::GUISupportQt (built for Qt 5) into a few component targets. We never
# use PCL's visualisation, and Qt 5 must not meet Qt 6 in one link, so drop it from those targets.
macro(pare_strip_pcl_qt5)
  foreach(pcl_target pcl_io pcl_features pcl_2d pcl_common pcl_search pcl_kdtree pcl_filters
                     pcl_registration pcl_sample_consensus pcl_octree)
    if(TARGET ${pcl_target})
      get_target_property(pcl_links ${pcl_target} INTERFACE_LINK_LIBRARIES)
      if(pcl_links)
        list(FILTER pcl_links EXCLUDE REGEX "GUISupportQt|Qt5")
        set_target_properties(${pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${pcl_links}")
      endif()
    endif()
  endforeach()
  list(FILTER PCL_LIBRARIES EXCLUDE REGEX "GUISupportQt|Qt5")
endmacro()
