# The OSMesa renderer core (ROS-free): pinhole cameras, one-pass RGB + depth + instance rendering,
# sensor effects, visibility, COCO dataset writing. Does not depend on `scene`; the scene glue
# (agri_fly_render_scene) is built only when the scene module is.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

agri_fly_add_module(render
  SOURCES camera_model.cpp osmesa_renderer.cpp gl_program.cpp shadow_frame.cpp lod_builders.cpp culling.cpp sky_model.cpp auto_exposure.cpp sensor_effects.cpp visibility.cpp dataset_writer.cpp camera_config.cpp
          frame_schedule.cpp capture_policy.cpp
  DEPS agri_fly_common PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
target_include_directories(agri_fly_render PRIVATE ${OpenCV_INCLUDE_DIRS})
# The sensor model's per-pixel passes are branch-free selects, which GCC vectorises only when it
# need not keep floating-point exception flags exact (nothing in agri_fly reads them).
set_source_files_properties(sensor_effects.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

agri_fly_add_gtest(test_render
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/render/test_renderer.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_sensor_effects.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_visibility_and_dataset.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_dataset_writer.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_camera_config.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_capture_policy.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_moving_parts.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_sun_shadows.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_sky_model.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/render/test_auto_exposure.cpp
  DEPS agri_fly_render)

# The planner's reading of the D455 model's holes against the depth behind them.
agri_fly_has_modules(AGRI_FLY_RENDER_HAS_PLANNING planning)
if(AGRI_FLY_RENDER_HAS_PLANNING)
  agri_fly_add_gtest(test_stereo_planning
    SOURCES ${PROJECT_SOURCE_DIR}/test/unit/render/test_stereo_planning.cpp
    DEPS agri_fly_render agri_fly_planning)
endif()

agri_fly_has_modules(AGRI_FLY_RENDER_HAS_SCENE scene)
set(AGRI_FLY_RENDER_BENCH_DEPS agri_fly_render)
set(AGRI_FLY_RENDER_BENCH_DEFS)
if(AGRI_FLY_RENDER_HAS_SCENE)
  agri_fly_add_module(render_scene SOURCES scene_adapter.cpp DEPS agri_fly_render agri_fly_scene)
  # The sky seen up through a canopy of the species' own leaves against Beer-Lambert (docs/renderer.md).
  agri_fly_add_gtest(test_canopy_gap_fraction
    SOURCES ${PROJECT_SOURCE_DIR}/test/unit/render/test_canopy_gap_fraction.cpp
    DEPS agri_fly_render_scene)
  # Shadows under generated plants against the scene's ray caster (docs/renderer.md, "Light").
  agri_fly_add_gtest(test_scene_shadows
    SOURCES ${PROJECT_SOURCE_DIR}/test/unit/render/test_scene_shadows.cpp
    DEPS agri_fly_render_scene)
  list(APPEND AGRI_FLY_RENDER_BENCH_DEPS agri_fly_render_scene)
  list(APPEND AGRI_FLY_RENDER_BENCH_DEFS AGRI_FLY_RENDER_WITH_SCENE=1)
endif()

# The canopy in the wind as the vertex shader draws it (docs/renderer.md, "Moving parts").
agri_fly_has_modules(AGRI_FLY_RENDER_HAS_SWAY sway)
if(AGRI_FLY_RENDER_HAS_SWAY)
  agri_fly_add_module(render_sway SOURCES sway_rig.cpp DEPS agri_fly_render agri_fly_sway)
  if(AGRI_FLY_RENDER_HAS_SCENE)
    list(APPEND AGRI_FLY_RENDER_BENCH_DEPS agri_fly_render_sway)
    list(APPEND AGRI_FLY_RENDER_BENCH_DEFS AGRI_FLY_RENDER_WITH_SWAY=1)
    agri_fly_add_gtest(test_sway_render
      SOURCES ${PROJECT_SOURCE_DIR}/test/unit/render/test_sway_render.cpp
      DEPS agri_fly_render_sway agri_fly_render_scene)
  endif()
endif()

# Benchmark: frames per second of the configured cameras, per-phase profile (scripts/bench_render).
agri_fly_add_bench(render DEPS ${AGRI_FLY_RENDER_BENCH_DEPS} DEFINITIONS ${AGRI_FLY_RENDER_BENCH_DEFS})

# rosrun agri_fly merge_dataset DIR: repair and merge a dataset an interrupted renderer left.
add_executable(merge_dataset merge_dataset_main.cpp)
target_link_libraries(merge_dataset agri_fly_render)
if(NOT AGRI_FLY_CORE_ONLY)
  install(TARGETS merge_dataset RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
