# One folder per module, dependencies running one way (README, "Architecture"):
#   core ← io ← identify ← eval;  io ← plant ← eval;  core/io ← plot, report.
# cablelash_module(NAME SOURCES... DEPENDS targets... PRIVATE_DEPENDS targets...) makes
# the target cablelash_NAME (alias cablelash::NAME) with its public headers in
# NAME/include/cablelash/NAME/ and its sources (and internal headers) in NAME/src/;
# called from NAME/CMakeLists.txt.
function(cablelash_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(target cablelash_${name})
  add_library(${target} ${M_SOURCES})
  add_library(cablelash::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME cablelash_${name})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${M_DEPENDS}
    PRIVATE ${M_PRIVATE_DEPENDS} $<BUILD_INTERFACE:cablelash_warnings> $<BUILD_INTERFACE:cablelash_sanitizers>)
  # Sanitizer flags must reach whoever links the library inside this build.
  target_link_libraries(${target} INTERFACE $<BUILD_INTERFACE:cablelash_sanitizers>)
  install(TARGETS ${target} EXPORT cablelash_${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/cablelash DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT cablelash_${name}Targets NAMESPACE cablelash::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
  set_property(GLOBAL APPEND PROPERTY CABLELASH_MODULES ${name})
endfunction()

add_subdirectory(core)
foreach(module io identify plant eval plot report)
  if(CABLELASH_MODULE_${module})
    add_subdirectory(${module})
  endif()
endforeach()
if(CABLELASH_MODULE_io)
  add_subdirectory(capi)  # libcablelash_compensator, the C ABI (not a module: no umbrella header)
endif()

# The umbrella header includes every module this build has.
get_property(_modules GLOBAL PROPERTY CABLELASH_MODULES)
set(CABLELASH_UMBRELLA_INCLUDES "")
foreach(_m IN LISTS _modules)
  file(GLOB _headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/include
       ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/include/cablelash/${_m}/*.hpp)
  list(SORT _headers)
  foreach(_h IN LISTS _headers)
    string(APPEND CABLELASH_UMBRELLA_INCLUDES "#include \"${_h}\"\n")
  endforeach()
endforeach()
configure_file(cablelash.hpp.in ${PROJECT_BINARY_DIR}/generated/cablelash/cablelash.hpp @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/generated/cablelash/cablelash.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cablelash)
