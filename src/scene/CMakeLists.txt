# Scenes: placement from scene files, part ids, LOD chunks, spatial queries, mesh / ground-truth
# export and import (assimp), plus the generate_scene tool and the scene benchmark.
find_package(assimp REQUIRED)
if(TARGET assimp::assimp)
  set(AGRI_FLY_ASSIMP_TARGET assimp::assimp)
else()
  set(AGRI_FLY_ASSIMP_TARGET ${ASSIMP_LIBRARIES})
endif()

agri_fly_add_module(scene
  SOURCES scene_params.cpp scene_manager_config.cpp scene.cpp bvh.cpp scene_mesh_io.cpp scene_export.cpp
  DEPS agri_fly_plants ${AGRI_FLY_ASSIMP_TARGET} nlohmann_json::nlohmann_json Threads::Threads)

# The command-line tool wrapped by scripts/generate_scene, built by default.
add_executable(generate_scene_tool generate_scene_tool.cpp)
target_link_libraries(generate_scene_tool agri_fly_scene)
if(NOT AGRI_FLY_CORE_ONLY)
  install(TARGETS generate_scene_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# Benchmark: scene build time and memory, query rates (scripts/bench_scene).
agri_fly_add_bench(scene DEPS agri_fly_scene)

file(GLOB AGRI_FLY_SCENE_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/scene/test_*.cpp)
if(AGRI_FLY_SCENE_TESTS)
  agri_fly_add_gtest(test_scene SOURCES ${AGRI_FLY_SCENE_TESTS} DEPS agri_fly_scene)
endif()
