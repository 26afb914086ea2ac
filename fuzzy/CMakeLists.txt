# The Sugeno engine and MATLAB .fis I/O, free of the controller that uses them.
faultnav_add_module(fuzzy SOURCES
  src/membership.cpp
  src/norms.cpp
  src/validate.cpp
  src/sugeno.cpp
  src/fis_io.cpp)
target_link_libraries(faultnav_fuzzy PUBLIC faultnav::core PRIVATE fmt::fmt)
