# Helpers shared by the module CMakeLists (src/<module>/CMakeLists.txt).

# agri_fly_add_module(<module> SOURCES ... [DEPS ...])
#   Builds the ROS-free core library agri_fly_<module>. DEPS are other targets (modules or
#   imported libraries); a module may only depend on what it names here.
function(agri_fly_add_module module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(agri_fly_${module} ${ARG_SOURCES})
  target_include_directories(agri_fly_${module} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(agri_fly_${module} PUBLIC ${ARG_DEPS})
  if(NOT AGRI_FLY_CORE_ONLY)
    install(TARGETS agri_fly_${module}
            ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
            LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  endif()
endfunction()

# agri_fly_add_gtest(<name> SOURCES ... [DEPS ...])
#   A gtest that runs without a roscore. Under catkin it joins `run_tests`; in a core-only
#   build it is a plain ctest. AGRI_FLY_SOURCE_DIR points tests at models/, config/, test/fixtures.
function(agri_fly_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT AGRI_FLY_TESTING)
    return()
  endif()
  if(AGRI_FLY_CORE_ONLY)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} ${ARG_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
    add_test(NAME ${name} COMMAND ${name} --gtest_output=xml:${CMAKE_BINARY_DIR}/test_results/gtest-${name}.xml)
  else()
    catkin_add_gtest(${name} ${ARG_SOURCES})
    if(TARGET ${name})
      target_link_libraries(${name} ${ARG_DEPS} ${GTEST_MAIN_LIBRARIES} Threads::Threads)
    endif()
  endif()
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE AGRI_FLY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# agri_fly_has_modules(<out-var> module...): TRUE when every named module is being built.
function(agri_fly_has_modules out)
  set(result TRUE)
  foreach(m ${ARGN})
    if(NOT TARGET agri_fly_${m})
      set(result FALSE)
    endif()
  endforeach()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# agri_fly_add_bench(<name> [DEPS ...] [DEFINITIONS ...])
#   The benchmark bench_<name>, built from bench/bench_<name>.cpp of the calling module and run by
#   scripts/bench_<name> (docs/benchmarks.md). Built by default so that a benchmark never rots.
function(agri_fly_add_bench name)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINITIONS" ${ARGN})
  add_executable(bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_${name}.cpp)
  target_link_libraries(bench_${name} ${ARG_DEPS})
  target_compile_definitions(bench_${name} PRIVATE AGRI_FLY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${ARG_DEFINITIONS})
  if(NOT AGRI_FLY_CORE_ONLY)
    install(TARGETS bench_${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
endfunction()
