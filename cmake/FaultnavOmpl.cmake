# Debian's OMPL config sets variables, not a target: wrap it once in an imported target.
# Included by the build and by the installed faultnav-config.cmake.
if(NOT TARGET faultnav_dep::ompl)
  find_package(ompl REQUIRED)
  add_library(faultnav_dep::ompl INTERFACE IMPORTED)
  set_target_properties(faultnav_dep::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
