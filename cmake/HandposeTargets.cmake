# handpose_library(NAME <name> INCLUDE <dir> SOURCES ... [PUBLIC ...] [PRIVATE ...])
# One library target per concern: handpose_<name>, also handpose::<name>; its
# public headers in <dir> (installed), our warnings, exported for find_package.
function(handpose_library)
  cmake_parse_arguments(L "" "NAME;INCLUDE" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target handpose_${L_NAME})
  add_library(${target} ${L_SOURCES})
  add_library(handpose::${L_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${L_NAME} OUTPUT_NAME handpose_${L_NAME})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${L_INCLUDE}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} handpose_warnings)
  add_dependencies(${target} handpose_version_header)
  install(TARGETS ${target} EXPORT handposeTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(NOT "${L_INCLUDE}" STREQUAL "${CMAKE_SOURCE_DIR}/shared/include")
    install(DIRECTORY ${L_INCLUDE}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# handpose_tool(<name> SOURCES ... LIBS ...): an installed command-line tool.
function(handpose_tool name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} CLI11::CLI11 handpose_warnings)
  add_dependencies(${name} handpose_version_header)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
