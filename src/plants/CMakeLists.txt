# Plant generators: Weber-Penn trees (weber_penn*.cpp), structural models of vines, crops and
# structures, and the factory that builds any of them by species name.
file(GLOB AGRI_FLY_PLANTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
agri_fly_add_module(plants SOURCES ${AGRI_FLY_PLANTS_SOURCES} DEPS agri_fly_common)

file(GLOB AGRI_FLY_PLANTS_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/plants/test_*.cpp)
if(AGRI_FLY_PLANTS_TESTS)
  agri_fly_add_gtest(test_plants SOURCES ${AGRI_FLY_PLANTS_TESTS} DEPS agri_fly_plants)
endif()

# Benchmarks: trees per species (scripts/bench_weber_penn), structural plants (scripts/bench_structural).
foreach(bench weber_penn structural)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_${bench}.cpp)
    add_executable(bench_${bench} ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_${bench}.cpp)
    target_link_libraries(bench_${bench} agri_fly_plants)
    target_compile_definitions(bench_${bench} PRIVATE AGRI_FLY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
