# Plant generators: Weber-Penn trees (weber_penn*.cpp), structural models of vines, crops and
# structures, and the factory that builds any of them by species name.
file(GLOB AGRI_FLY_PLANTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
agri_fly_add_module(plants SOURCES ${AGRI_FLY_PLANTS_SOURCES} DEPS agri_fly_common)

file(GLOB AGRI_FLY_PLANTS_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/plants/test_*.cpp)
if(AGRI_FLY_PLANTS_TESTS)
  agri_fly_add_gtest(test_plants SOURCES ${AGRI_FLY_PLANTS_TESTS} DEPS agri_fly_plants)
endif()

# Benchmarks: trees per species (scripts/bench_weber_penn), structural plants (scripts/bench_structural).
agri_fly_add_bench(weber_penn DEPS agri_fly_plants)
agri_fly_add_bench(structural DEPS agri_fly_plants)
