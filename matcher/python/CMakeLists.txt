# The `handpose` Python module (pybind11), for Debian's python3: installed to
# <prefix>/lib/python3/dist-packages, beside the libraries it loads.
pybind11_add_module(handpose_python MODULE NO_EXTRAS
  src/module.cc src/bind_database.cc src/bind_frames.cc src/bind_estimator.cc src/numpy_image.cc)
set_target_properties(handpose_python PROPERTIES OUTPUT_NAME handpose
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(handpose_python PRIVATE handpose_matcher handpose_eval fmt::fmt
                      handpose_warnings)
add_dependencies(handpose_python handpose_version_header)
set(HANDPOSE_INSTALL_PYTHON_DIR lib/python3/dist-packages)
file(RELATIVE_PATH python_to_libdir /${HANDPOSE_INSTALL_PYTHON_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(handpose_python PROPERTIES INSTALL_RPATH "$ORIGIN/${python_to_libdir}")
install(TARGETS handpose_python LIBRARY DESTINATION ${HANDPOSE_INSTALL_PYTHON_DIR})
