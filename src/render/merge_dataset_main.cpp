// merge_dataset DIR: repairs a dataset left by an interrupted writer (a renderer killed
// mid-capture) and writes its annotations.json and camera_poses.json (docs/renderer.md).
#include <cstdio>
#include <exception>
#include <filesystem>

#include "agri_fly/render/dataset_writer.h"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: merge_dataset DIR  (a dataset dir with annotations.jsonl)\n");
    return 1;
  }
  const std::string dir = argv[1];
  if (!std::filesystem::exists(dir + "/annotations.jsonl")) {
    std::fprintf(stderr, "merge_dataset: %s/annotations.jsonl: missing (not a dataset dir)\n", dir.c_str());
    return 1;
  }
  try {
    const agri_fly::DatasetRepair r = agri_fly::mergeDataset(dir);
    std::printf("merge_dataset: %s: %zu frames; dropped %zu incomplete lines, removed %zu unannotated or temporary files\n",
                dir.c_str(), r.frames, r.dropped_lines, r.removed_files);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "merge_dataset: %s\n", e.what());
    return 1;
  }
  return 0;
}
