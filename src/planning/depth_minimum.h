#pragma once
// The smallest of a run of depth-grid cells, for the planner's per-frame passes (private to the
// planning module). The grid holds no NaN (prepareFrame cleans every pixel), so a minimum in eight
// independent lanes, which vectorises, equals std::min_element's, which does not.
#include <algorithm>
#include <limits>

namespace agri_fly {
namespace planning_detail {

/// min(begin[0], ..., end[-1]) [m]; +inf for an empty run.
inline float depthMinimum(const float* begin, const float* end) {
  constexpr int kLanes = 8;
  float lane[kLanes];
  std::fill(lane, lane + kLanes, std::numeric_limits<float>::infinity());
  const float* p = begin;
  for (; end - p >= kLanes; p += kLanes)
    for (int j = 0; j < kLanes; ++j) lane[j] = p[j] < lane[j] ? p[j] : lane[j];
  float m = *std::min_element(lane, lane + kLanes);
  for (; p < end; ++p) m = *p < m ? *p : m;
  return m;
}

}  // namespace planning_detail
}  // namespace agri_fly
