# faultnav's Python package: faultnav/*.py (the API) over the compiled faultnav._faultnav.
# The build tree holds a usable package in ${CMAKE_CURRENT_BINARY_DIR} (PYTHONPATH for the
# tests); `cmake --install` puts it in <prefix>/lib/python3/dist-packages/faultnav.

pybind11_add_module(_faultnav MODULE NO_EXTRAS src/module.cpp src/bind_robot.cpp src/bind_scene.cpp src/bind_runs.cpp
                    src/bind_fuzzy.cpp src/bind_parameters.cpp)
faultnav_apply_build_options(_faultnav)
target_link_libraries(_faultnav PRIVATE faultnav_app)
set(FAULTNAV_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/faultnav)
set(FAULTNAV_PYTHON_INSTALL_DIR lib/python3/dist-packages/faultnav)
# From <prefix>/lib/python3/dist-packages/faultnav back to <prefix>/<libdir>.
set_target_properties(_faultnav PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FAULTNAV_PYTHON_PACKAGE_DIR}
                                           INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")

set(faultnav_python_sources __init__.py fis.py _faultnav.pyi py.typed)
set(faultnav_python_copies)
foreach(file IN LISTS faultnav_python_sources)
  add_custom_command(OUTPUT ${FAULTNAV_PYTHON_PACKAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/faultnav/${file}
            ${FAULTNAV_PYTHON_PACKAGE_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/faultnav/${file})
  list(APPEND faultnav_python_copies ${FAULTNAV_PYTHON_PACKAGE_DIR}/${file})
  install(FILES faultnav/${file} DESTINATION ${FAULTNAV_PYTHON_INSTALL_DIR})
endforeach()
add_custom_target(faultnav_python_files ALL DEPENDS ${faultnav_python_copies})
add_dependencies(_faultnav faultnav_python_files)
install(TARGETS _faultnav LIBRARY DESTINATION ${FAULTNAV_PYTHON_INSTALL_DIR})

if(FAULTNAV_BUILD_TESTS)
  # One ctest per test file, so that they run in parallel; label python.
  file(GLOB faultnav_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file IN LISTS faultnav_python_tests)
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${test_name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg;FAULTNAV_CLI=$<TARGET_FILE:faultnav_cli>;FAULTNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
