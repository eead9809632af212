# libcablelash_compensator: the C ABI of the stepping compensator (include/cablelash/
# compensator.h), a shared library with only the cl_* symbols visible; the static modules
# it is made of (core, io) are inside it, so a C controller links it and nothing else.
add_library(cablelash_compensator SHARED src/compensator_c.cpp)
add_library(cablelash::compensator ALIAS cablelash_compensator)
target_include_directories(cablelash_compensator PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cablelash_compensator PRIVATE cablelash::io cablelash_warnings cablelash_sanitizers)
set_target_properties(cablelash_compensator PROPERTIES
  OUTPUT_NAME cablelash_compensator
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Nothing of the static libraries' symbols (libstdc++'s, Eigen's) leaks out of it.
target_link_options(cablelash_compensator PRIVATE "LINKER:--exclude-libs,ALL")
install(TARGETS cablelash_compensator EXPORT cablelash_compensatorTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/cablelash/compensator.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cablelash)
install(EXPORT cablelash_compensatorTargets NAMESPACE cablelash::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
