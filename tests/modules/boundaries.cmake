# The module boundaries (README, "Architecture": core needs Eigen alone; identify needs no
# SUNDIALS, OpenCV or CLI11), proved on the main build in seconds instead of by rebuilding
# the project in private trees. Four kinds of check, each one test (label `modules`):
#   modules.links.<m>         the link closure CMake computed for cablelash_<m> (this file,
#                             at configure time, into modules/links.cmake) names no
#                             forbidden package or module (check_links.cmake);
#   modules.symbols.<m>       the library's undefined symbols (nm) name none of them
#                             (check_symbols.sh; core: only std, the C library, Eigen);
#   modules.headers_read.<m>  no object of the module read a forbidden header (ninja's
#                             record of every header each compile read; check_headers_read.sh);
#   modules.core_header.<h>   each public core header compiles alone, one TU, with only the
#                             core and Eigen include paths, and reads nothing else
#                             (check_header_alone.sh);
#   modules.configure.<name>  the project configures with the other packages hidden and
#                             turns on exactly the expected modules (configure only).
# The one from-scratch build kept (modules.identify_without_sundials, run.cmake: the
# partial build's own unit tests build and pass with SUNDIALS, OpenCV and CLI11 hidden,
# which no check of the full build can show) is in the deep lane (.ci/run).
set(_mod_dir ${CMAKE_CURRENT_SOURCE_DIR}/modules)
set(_mod_work ${CMAKE_CURRENT_BINARY_DIR}/modules)

# Forbidden per module: link-closure items (regexes on target/library names), symbol
# regexes (demangled), header path regexes.
set(_forbid_links_core "nlohmann|TBB|tbb|Ceres|ceres|glog|gflags|SUNDIALS|sundials|opencv|CLI11|NLopt|nlopt|PNG|png|cmark|cablelash_(io|identify|plant|eval|plot|report)")
set(_forbid_links_identify "SUNDIALS|sundials|opencv|CLI11|cablelash_(plant|eval|plot|cli)")
# (Symbols: anywhere in the demangled name, template arguments included.)
set(_forbid_symbols_core "(^|[^A-Za-z0-9_])(nlohmann|tbb|oneapi|ceres|google|gflags|cv|CLI|nlopt|fmt)::|^(CVode|N_V|SUN|png_|cmark_|nlopt_)")
set(_forbid_symbols_identify "(^|[^A-Za-z0-9_])(cv|CLI|nlopt)::|^(CVode|N_V|SUN|IDA|KIN|ARK)")
set(_forbid_headers_identify "/usr/include/(sundials|cvode|nvector|sunlinsol|sunmatrix|opencv4|CLI)/|/lib/(plant|eval|plot)/include/|/apps/")

# The link closure of a target: LINK_LIBRARIES and, through every target reached,
# INTERFACE_LINK_LIBRARIES ($<BUILD_INTERFACE:x> and $<LINK_ONLY:x> read as x; aliases
# resolved), written once for the tests to read.
function(_cablelash_link_closure target out)
  set(seen)
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      list(APPEND todo ${aliased})
      continue()
    endif()
    set(deps)
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    foreach(d IN LISTS deps)
      set(prev "")
      while(NOT d STREQUAL prev)  # $<LINK_ONLY:$<BUILD_INTERFACE:x>> too
        set(prev "${d}")
        string(REGEX REPLACE "^\\$<(BUILD_INTERFACE|LINK_ONLY):(.*)>$" "\\2" d "${d}")
      endwhile()
      if(NOT d STREQUAL "")
        list(APPEND todo "${d}")
      endif()
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen ${target})
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

set(_links_file ${_mod_work}/links.cmake)
set(_links_text "# Written by tests/modules/boundaries.cmake at configure time.\n")
foreach(m core identify)
  _cablelash_link_closure(cablelash_${m} _closure)
  string(APPEND _links_text "set(CLOSURE_${m} \"${_closure}\")\n")
endforeach()
file(WRITE ${_links_file} "${_links_text}")

foreach(m core identify)
  add_test(NAME modules.links.${m}
    COMMAND ${CMAKE_COMMAND} -DLINKS_FILE=${_links_file} -DMODULE=${m}
      "-DFORBIDDEN=${_forbid_links_${m}}" -P ${_mod_dir}/check_links.cmake)
endforeach()

# Undefined symbols of the libraries as built.
# core: also every cablelash symbol it uses is its own (it calls no other module).
add_test(NAME modules.symbols.core
  COMMAND bash ${_mod_dir}/check_symbols.sh --closed cablelash:: --forbid "${_forbid_symbols_core}"
    $<TARGET_FILE:cablelash_core>)
add_test(NAME modules.symbols.identify
  COMMAND bash ${_mod_dir}/check_symbols.sh --forbid "${_forbid_symbols_identify}" $<TARGET_FILE:cablelash_identify>)

# Headers every object of the module read (ninja -t deps; Ninja builds only). core: only
# its own folders, Eigen and the C/C++ standard library's.
get_target_property(_eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME modules.headers_read.core
  COMMAND bash ${_mod_dir}/check_headers_read.sh ${PROJECT_BINARY_DIR} lib/core/CMakeFiles/cablelash_core.dir/
    --allow ${PROJECT_SOURCE_DIR}/lib/core/include ${PROJECT_SOURCE_DIR}/lib/core/src ${PROJECT_BINARY_DIR}/generated
            ${_eigen_includes})
add_test(NAME modules.headers_read.identify
  COMMAND bash ${_mod_dir}/check_headers_read.sh ${PROJECT_BINARY_DIR} lib/identify/CMakeFiles/cablelash_identify.dir/
    --forbid "${_forbid_headers_identify}")

# Each public core header alone.
file(GLOB _core_headers RELATIVE ${PROJECT_SOURCE_DIR}/lib/core/include
  ${PROJECT_SOURCE_DIR}/lib/core/include/cablelash/core/*.hpp)
list(APPEND _core_headers cablelash/core/version.hpp)  # generated into build/generated
foreach(h IN LISTS _core_headers)
  get_filename_component(_stem ${h} NAME_WE)
  add_test(NAME modules.core_header.${_stem}
    COMMAND bash ${_mod_dir}/check_header_alone.sh ${CMAKE_CXX_COMPILER} ${h} ${_mod_work}/header_${_stem}
      ${PROJECT_SOURCE_DIR}/lib/core/include ${PROJECT_BINARY_DIR}/generated ${_eigen_includes})
endforeach()

# The configure step with packages hidden (no build): CMake's module logic.
function(_cablelash_module_configure name)
  cmake_parse_arguments(B "" "" "MODULES;HIDE" ${ARGN})
  string(REPLACE ";" "\\;" modules "${B_MODULES}")
  string(REPLACE ";" "\\;" hide "${B_HIDE}")
  add_test(NAME modules.configure.${name}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${_mod_work}/configure-${name}
      -DMODULES=${modules} -DHIDE=${hide} -DGENERATOR=Ninja -DCONFIGURE_ONLY=ON
      -P ${_mod_dir}/run.cmake)
endfunction()
_cablelash_module_configure(core_alone MODULES core HIDE nlohmann_json TBB Ceres SUNDIALS OpenCV CLI11)
_cablelash_module_configure(identify_without_sundials MODULES core io identify report HIDE SUNDIALS OpenCV CLI11)

get_property(_mod_tests DIRECTORY PROPERTY TESTS)
list(FILTER _mod_tests INCLUDE REGEX "^modules\\.")
set_tests_properties(${_mod_tests} PROPERTIES LABELS modules TIMEOUT 120)

# The one from-scratch build, deep lane only (labels deep, slow; .ci/run).
# (Lists passed as the old cablelash_module_build did: ';' escaped, the argument unquoted.)
set(_deep_modules core io identify report)
set(_deep_hide SUNDIALS OpenCV CLI11)
set(_deep_forbidden /usr/include/sundials /usr/include/cvode /usr/include/nvector /usr/include/opencv4 /usr/include/CLI)
string(REPLACE ";" "\\;" _deep_modules "${_deep_modules}")
string(REPLACE ";" "\\;" _deep_hide "${_deep_hide}")
string(REPLACE ";" "\\;" _deep_forbidden "${_deep_forbidden}")
# Its tree is a sibling of this build folder (build/ -> build-identify_without_sundials/), so
# every compile line, relative to the repository as ccache's CCACHE_BASEDIR makes it, is the
# main build's: the objects both builds share come from ccache (the partial configure's own
# compile lines are the same; a header of a hidden package read would still show in
# `ninja -t deps`, which ccache reproduces). Measured idle: 344 s cold, about a minute warm.
add_test(NAME modules.identify_without_sundials
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}-identify_without_sundials
    -DMODULES=${_deep_modules} -DHIDE=${_deep_hide} -DFORBIDDEN=${_deep_forbidden}
    -DGENERATOR=Ninja "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${_mod_dir}/run.cmake)
set_tests_properties(modules.identify_without_sundials PROPERTIES TIMEOUT 1500 LABELS "modules;deep;slow"
  ENVIRONMENT "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}")
