#pragma once
// Writes annotated image datasets: per frame an RGB PNG, a depth PNG (uint16 millimetres, 0 = no
// data), an instance PNG (part id = R + 256 G + 65536 B, as COCO panoptic) and, for the whole set,
// COCO-style annotations.json (bbox, area, RLE segmentation, iscrowd = 0, attributes visibility and
// part_id) plus camera_poses.json. Every file is written to a temporary name and renamed, so an
// error never leaves a half-written file behind.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "agri_fly/common/part.h"

namespace agri_fly {

struct PinholeCameraParams;
struct RenderedFrame;

struct DatasetWriterParams {
  /// Category names in id order (COCO ids start at 1). Names a resolver returns that are not here
  /// are appended in order of first appearance.
  std::vector<std::string> categories = {"almond", "apple", "grape", "strawberry", "tomato", "leaf", "branch", "trunk"};
  int min_visible_px = 4;        ///< parts with fewer visible pixels are not annotated
  bool write_depth = true;
  bool write_instance = true;
  bool write_segmentation = true;  ///< uncompressed COCO RLE per annotation
  /// annotations.json is rewritten every this many frames (and on flush / destruction).
  int flush_every_frames = 10;

  std::string validate() const;
};

class DatasetWriter {
 public:
  /// Maps a part id to its category name ("" = do not annotate this part).
  using CategoryResolver = std::function<std::string(PartId)>;

  /// Creates `dir`, dir/images, dir/depth, dir/instance. Throws std::runtime_error if it cannot.
  DatasetWriter(std::string dir, CategoryResolver resolver, const DatasetWriterParams& params = DatasetWriterParams());
  ~DatasetWriter();  ///< flushes (errors are swallowed; call flush() to see them)
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Adds one frame taken by `camera_name` at `stamp_ns` (sim time) from `world_T_optical`.
  /// `frame` needs rgb and instance (depth optional); `visible_fraction` maps part ids to their
  /// visible fraction (from computeVisibility) and may be empty. Returns the RGB image's path
  /// relative to the dataset dir. Throws std::runtime_error on a write failure.
  std::string addFrame(const std::string& camera_name, std::int64_t stamp_ns, const PinholeCameraParams& camera,
                       const Eigen::Isometry3d& world_T_optical, const RenderedFrame& frame,
                       const std::unordered_map<PartId, double>& visible_fraction);
  /// Writes annotations.json and camera_poses.json now.
  void flush();
  std::size_t frameCount() const;
  std::size_t annotationCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
/// Throws std::runtime_error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace agri_fly
