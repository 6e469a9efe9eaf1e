// The C++ planners the depth_planner node can load by name (~planner_class; planner_plugins.xml).
// A user's package registers its own class the same way.
#include <pluginlib/class_list_macros.hpp>

#include "agri_fly/planning/line_planner.h"
#include "agri_fly/planning/replanner.h"

PLUGINLIB_EXPORT_CLASS(agri_fly::Replanner, agri_fly::Planner)
PLUGINLIB_EXPORT_CLASS(agri_fly::LinePlanner, agri_fly::Planner)
