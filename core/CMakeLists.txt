# What every module shares and none owns: faultnav::Error, span, the field checks of every
# validate() and the parameter tables they read, text input, the shipped-data lookup, planar pose types, and the generated
# version header.
faultnav_add_module(core SOURCES
  src/text_input.cpp
  src/field_checks.cpp
  src/parameter_table.cpp
  src/data_dir.cpp)
target_link_libraries(faultnav_core PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
# data_dir(): where the shipped data is, relative to the installed library and absolute.
file(RELATIVE_PATH faultnav_lib_to_data ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/faultnav)
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "FAULTNAV_LIB_TO_DATA=\"${faultnav_lib_to_data}\";FAULTNAV_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/faultnav\";FAULTNAV_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
target_include_directories(faultnav_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
