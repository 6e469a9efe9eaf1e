// The dataset writer's append-only annotations and its repair: frames are added as lines, never
// by rewriting annotations.json; a writer killed at any point leaves a directory that
// repairDataset/mergeDataset turn into a consistent COCO set (every image on disk annotated,
// every annotated image on disk).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/dataset_writer.h"
#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {
namespace {

namespace fs = std::filesystem;

// Part ids of the synthetic frames: 1 fruit, 2 leaf, 3 trunk, 4 branch.
std::string category(PartId id) {
  switch (id) {
    case 1: return "almond";
    case 2: return "leaf";
    case 3: return "trunk";
    case 4: return "branch";
    default: return "";
  }
}

// A 32x24 frame with one rectangle per part, shifted by `k` so that frames differ.
RenderedFrame syntheticFrame(int k) {
  RenderedFrame f;
  f.width_px = 32;
  f.height_px = 24;
  const std::size_t n = 32 * 24;
  f.rgb.assign(n * 3, static_cast<std::uint8_t>(10 * k));
  f.depth_m.assign(n, 2.0f + 0.1f * k);
  f.instance.assign(n, kNoPart);
  for (PartId id = 1; id <= 4; ++id) {
    for (int v = 2; v < 10; ++v) {
      for (int u = 0; u < 5; ++u) f.instance[f.index((7 * id + k + u) % 32, v + static_cast<int>(id) * 3 % 12)] = id;
    }
  }
  return f;
}

PinholeCameraParams smallCamera() {
  PinholeCameraParams c;
  c.width_px = 32;
  c.height_px = 24;
  c.setHorizontalFov(70.0);
  return c;
}

std::string tempDir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("agri_fly_dataset_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

DatasetWriterParams synchronous() {
  DatasetWriterParams p;
  p.max_queued_frames = 0;
  return p;
}

void addFrames(DatasetWriter* w, int from, int to) {
  for (int k = from; k < to; ++k) {
    w->addFrame("left", 1000 * (k + 1), smallCamera(), Eigen::Isometry3d::Identity(), syntheticFrame(k), {});
  }
}

// The invariant a user relies on: annotations.json lists exactly the images on disk, each with
// its depth and instance file, and every annotation points at a listed image.
void expectConsistent(const std::string& dir, std::size_t frames) {
  const nlohmann::json coco = nlohmann::json::parse(readFile(dir + "/annotations.json"));
  std::set<std::string> listed;
  std::set<int> image_ids;
  for (const auto& image : coco["images"]) {
    for (const char* key : {"file_name", "depth_file", "instance_file"}) {
      const std::string f = image[key];
      EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
      listed.insert(f);
    }
    image_ids.insert(image["id"].get<int>());
  }
  EXPECT_EQ(coco["images"].size(), frames);
  std::set<std::string> on_disk;
  for (const char* sub : {"images", "depth", "instance"}) {
    for (const auto& e : fs::directory_iterator(dir + "/" + sub)) on_disk.insert(std::string(sub) + "/" + e.path().filename().string());
  }
  EXPECT_EQ(on_disk, listed);
  for (const auto& a : coco["annotations"]) EXPECT_TRUE(image_ids.count(a["image_id"].get<int>()));
  for (const auto& e : fs::recursive_directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  const nlohmann::json poses = nlohmann::json::parse(readFile(dir + "/camera_poses.json"));
  EXPECT_EQ(poses["frames"].size(), frames);
}

TEST(DatasetWriterLines, EachFrameAppendsOneLineAndAnnotationsJsonWaitsForTheMerge) {
  const std::string dir = tempDir("append");
  DatasetWriter w(dir, category, synchronous());
  std::string before;
  for (int k = 0; k < 4; ++k) {
    addFrames(&w, k, k + 1);
    const std::string now = readFile(dir + "/annotations.jsonl");
    ASSERT_EQ(now.compare(0, before.size(), before), 0) << "earlier lines changed";  // appended, not rewritten
    const std::string added = now.substr(before.size());
    EXPECT_EQ(std::count(added.begin(), added.end(), '\n'), 1);
    EXPECT_EQ(added.back(), '\n');
    before = now;
    EXPECT_FALSE(fs::exists(dir + "/annotations.json"));
  }
  w.close();
  expectConsistent(dir, 4);
  fs::remove_all(dir);
}

TEST(DatasetWriterLines, EachImageRecordsItsExposure) {
  const std::string dir = tempDir("exposure");
  DatasetWriter w(dir, category, synchronous());
  for (const float gain : {1.0f, 2.0f, 0.25f}) {
    RenderedFrame f = syntheticFrame(0);
    f.exposure = gain;
    w.addFrame("left", static_cast<std::int64_t>(1000 / gain), smallCamera(), Eigen::Isometry3d::Identity(), std::move(f), {});
  }
  w.close();
  const nlohmann::json coco = nlohmann::json::parse(readFile(dir + "/annotations.json"));
  std::multiset<double> evs;
  for (const auto& image : coco["images"]) evs.insert(image["exposure_ev"].get<double>());
  EXPECT_EQ(evs, (std::multiset<double>{-2.0, 0.0, 1.0}));
  fs::remove_all(dir);
}

TEST(DatasetWriterLines, FruitAndTrunksByDefaultLeavesAndBranchesOnRequest) {
  std::map<std::string, int> counts_default, counts_all;
  for (auto* counts : {&counts_default, &counts_all}) {
    const std::string dir = tempDir("annotate");
    DatasetWriterParams p = synchronous();
    if (counts == &counts_all) p.annotate = {"fruit", "trunk", "branch", "leaf"};
    {
      DatasetWriter w(dir, category, p);
      addFrames(&w, 0, 2);
    }
    const nlohmann::json coco = nlohmann::json::parse(readFile(dir + "/annotations.json"));
    std::map<int, std::string> names;
    for (const auto& c : coco["categories"]) names[c["id"]] = c["name"];
    for (const auto& a : coco["annotations"]) ++(*counts)[names[a["category_id"]]];
    fs::remove_all(dir);
  }
  EXPECT_EQ(counts_default, (std::map<std::string, int>{{"almond", 2}, {"trunk", 2}}));
  EXPECT_EQ(counts_all, (std::map<std::string, int>{{"almond", 2}, {"branch", 2}, {"leaf", 2}, {"trunk", 2}}));
}

TEST(DatasetWriterLines, AResumedDatasetMergesToWhatOneWriterWrites) {
  const std::string once = tempDir("once"), twice = tempDir("twice");
  {
    DatasetWriter w(once, category, synchronous());
    addFrames(&w, 0, 5);
  }
  {
    DatasetWriter w(twice, category, synchronous());
    addFrames(&w, 0, 3);
  }
  {
    DatasetWriter w(twice, category, synchronous());
    addFrames(&w, 3, 5);
    addFrames(&w, 1, 2);  // the same frame again replaces the earlier one
  }
  const nlohmann::json a = nlohmann::json::parse(readFile(once + "/annotations.json"));
  const nlohmann::json b = nlohmann::json::parse(readFile(twice + "/annotations.json"));
  ASSERT_EQ(b["images"].size(), 5u);
  // Same frames and annotations; the replaced frame moved to the end (image ids follow the lines).
  std::map<std::string, nlohmann::json> by_file_a, by_file_b;
  for (const auto& i : a["images"]) by_file_a[i["file_name"]] = i;
  for (const auto& i : b["images"]) by_file_b[i["file_name"]] = i;
  ASSERT_EQ(by_file_a.size(), by_file_b.size());
  EXPECT_EQ(b["images"].back()["file_name"], "images/left_2000.png");
  EXPECT_EQ(a["annotations"].size(), b["annotations"].size());
  expectConsistent(twice, 5);
  fs::remove_all(once);
  fs::remove_all(twice);
}

// A kill leaves one of: a frame's PNGs without its line (killed between the two), a line cut
// anywhere (killed during the append), a temporary PNG (killed during an image write). Every cut
// point of the last line is tried.
TEST(DatasetWriterLines, RepairAfterAKillAtAnyPointKeepsExactlyTheCompleteFrames) {
  const std::string full = tempDir("full");
  {
    DatasetWriter w(full, category, synchronous());
    addFrames(&w, 0, 4);
  }
  const std::string lines = readFile(full + "/annotations.jsonl");
  const std::size_t last_start = lines.rfind('\n', lines.size() - 2) + 1;
  const std::size_t line_size = lines.size() - last_start;
  for (std::size_t cut = last_start; cut < lines.size(); cut += std::max<std::size_t>(1, line_size / 37)) {
    const std::string dir = tempDir("cut");
    fs::copy(full, dir, fs::copy_options::recursive);
    fs::remove(dir + "/annotations.json");
    fs::remove(dir + "/camera_poses.json");
    {
      std::ofstream out(dir + "/annotations.jsonl", std::ios::binary | std::ios::trunc);
      out << lines.substr(0, cut);
    }
    std::ofstream(dir + "/images/left_9000.png.tmp") << "half an image";
    const DatasetRepair r = mergeDataset(dir);
    EXPECT_EQ(r.frames, 3u) << "cut at " << cut;
    EXPECT_EQ(r.dropped_lines, cut > last_start ? 1u : 0u) << "cut at " << cut;
    EXPECT_EQ(r.removed_files, 4u) << "cut at " << cut;  // the last frame's 3 PNGs + the temporary one
    expectConsistent(dir, 3);
    // A writer opened on the repaired set goes on from there.
    {
      DatasetWriter w(dir, category, synchronous());
      addFrames(&w, 3, 4);
    }
    EXPECT_EQ(readFile(dir + "/annotations.json"), readFile(full + "/annotations.json"));
    fs::remove_all(dir);
  }
  fs::remove_all(full);
}

// The real thing: a process writing frames on the background thread is SIGKILLed at whatever
// point it has reached; the merge leaves a consistent set of at least the frames whose lines
// were complete when it died.
TEST(DatasetWriterLines, AWriterKilledMidStreamLeavesAConsistentDataset) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::string dir = tempDir("killed");
    fs::create_directories(dir);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      DatasetWriter w(dir, category);
      for (int k = 0;; ++k) addFrames(&w, k, k + 1);
    }
    // Wait until a few frames are in, then kill at a point that varies with the attempt.
    for (int i = 0; i < 2000; ++i) {
      const std::string text = readFile(dir + "/annotations.jsonl");
      if (std::count(text.begin(), text.end(), '\n') >= 3 + attempt) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300 * attempt));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    const std::string text = readFile(dir + "/annotations.jsonl");
    const std::size_t complete = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    ASSERT_GE(complete, 3u);
    const DatasetRepair r = mergeDataset(dir);
    EXPECT_EQ(r.frames, complete);
    expectConsistent(dir, complete);
    fs::remove_all(dir);
  }
}

TEST(DatasetWriterLines, MergeReportsAnUnwritableDirectory) {
  EXPECT_THROW(mergeDataset("/proc/agri_fly_no_dataset"), std::runtime_error);
  DatasetWriterParams bad;
  bad.annotate = {""};
  EXPECT_FALSE(bad.validate().empty());
}

}  // namespace
}  // namespace agri_fly
