file(GLOB AGRI_FLY_MISSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
agri_fly_add_module(mission SOURCES ${AGRI_FLY_MISSION_SOURCES} DEPS agri_fly_common agri_fly_scene nlohmann_json::nlohmann_json)

file(GLOB AGRI_FLY_MISSION_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/mission/test_*.cpp)
agri_fly_add_gtest(test_mission SOURCES ${AGRI_FLY_MISSION_TESTS} DEPS agri_fly_mission)
