#pragma once
// Writes annotated image datasets: per frame an RGB PNG, a depth PNG (uint16 millimetres, 0 = no
// data), an instance PNG (part id = R + 256 G + 65536 B, as COCO panoptic) and one line of
// annotations.jsonl (the frame's image entry, camera pose and annotations: bbox, area, RLE
// segmentation, iscrowd = 0, attributes visibility and part_id). The PNGs are written to temporary
// names and renamed, then the line is appended in one write: a process killed at any point leaves
// at most one image without its line, or a truncated last line, which repairDataset() removes.
// mergeDataset() (at close(), flush(), on the next open, or `merge_dataset DIR`) turns the lines
// into COCO annotations.json and camera_poses.json; nothing is rewritten while frames come in.
// Encoding and writing run on a background thread (bounded queue, frames in submission order) so
// that the render thread does not wait for PNG compression; the files are the same bytes as when
// written synchronously.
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
  /// What is annotated: category names, plus "fruit" for every category that is not leaf, branch
  /// or trunk. Leaf and branch masks are most of a canopy frame's annotations (megabytes each).
  std::vector<std::string> annotate = {"fruit", "trunk"};
  int min_visible_px = 4;        ///< parts with fewer visible pixels are not annotated
  bool write_depth = true;
  bool write_instance = true;
  bool write_segmentation = true;  ///< uncompressed COCO RLE per annotation
  /// Frames waiting for the background writer; addFrame blocks while the queue is full (nothing
  /// is dropped). 0: encode and write synchronously in addFrame.
  int max_queued_frames = 4;

  std::string validate() const;
};

class DatasetWriter {
 public:
  /// Maps a part id to its category name ("" = do not annotate this part).
  using CategoryResolver = std::function<std::string(PartId)>;

  /// Creates `dir`, dir/images, dir/depth, dir/instance. A dataset already there is repaired and
  /// merged (repairDataset, mergeDataset) and new frames are added to it; a frame with the stem
  /// (camera, stamp) of an earlier one replaces it. Throws std::runtime_error if it cannot.
  DatasetWriter(std::string dir, CategoryResolver resolver, const DatasetWriterParams& params = DatasetWriterParams());
  /// close(); an error it reports is printed to stderr (a destructor cannot throw: call close()
  /// to receive it as an exception).
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Adds one frame taken by `camera_name` at `stamp_ns` (sim time) from `world_T_optical`.
  /// `frame` needs rgb and instance (depth optional); `visible_fraction` maps part ids to their
  /// visible fraction (from computeVisibility) and may be empty. Both are taken by value: move
  /// them in to avoid a copy. Returns the RGB image's path relative to the dataset dir (written
  /// later when asynchronous). Throws std::runtime_error on a frame without rgb or instance, and
  /// on a write failure: of this frame when synchronous, else of an earlier frame whose
  /// background write failed (each failure is reported once, by the next addFrame, flush or close).
  std::string addFrame(const std::string& camera_name, std::int64_t stamp_ns, const PinholeCameraParams& camera,
                       const Eigen::Isometry3d& world_T_optical, RenderedFrame frame,
                       std::unordered_map<PartId, double> visible_fraction);
  /// Waits for the queued frames, then merges annotations.json and camera_poses.json now.
  /// Throws std::runtime_error on a failure (of this write or of a queued frame's).
  void flush();
  /// Waits for the queued frames, stops the background thread and merges the JSON files; later
  /// addFrame calls throw. Throws like flush. Idempotent.
  void close();
  std::size_t frameCount() const;       ///< frames this writer wrote (waits for the queued ones)
  std::size_t annotationCount() const;  ///< annotations this writer wrote (waits for the queued frames)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What repairDataset found and removed.
struct DatasetRepair {
  std::size_t frames = 0;          ///< frames (lines) kept
  std::size_t dropped_lines = 0;   ///< truncated, unreadable, superseded or missing an image
  std::size_t removed_files = 0;   ///< images without a line and temporary files
};

/// Makes the dataset in `dir` consistent after any interruption: keeps the complete lines of
/// annotations.jsonl whose image files all exist (the last line per image file), then deletes
/// the PNGs under images/, depth/, instance/ that no kept line names and every *.tmp. Throws
/// std::runtime_error naming the file on an I/O failure. A directory without a dataset: no-op.
DatasetRepair repairDataset(const std::string& dir);

/// repairDataset, then writes COCO annotations.json (image ids in line order from 1, categories
/// `categories` in order, then new names in order of first appearance) and camera_poses.json
/// atomically. Returns the repair's account. Throws like repairDataset.
DatasetRepair mergeDataset(const std::string& dir,
                           const std::vector<std::string>& categories = DatasetWriterParams().categories);

}  // namespace agri_fly
