// Fruit visibility against brute-force ray casting, and the COCO dataset writer's round trip.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "agri_fly/common/random.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/dataset_writer.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/visibility.h"
#include "analytic_meshes.h"

namespace agri_fly {
namespace {

using test::lookAt;

struct TestScene {
  std::vector<TriangleMesh> meshes;
  std::vector<PartType> types{PartType::kGround};  // index = part id
  PartId add(TriangleMesh m, PartType type) {
    const PartId id = static_cast<PartId>(types.size());
    for (auto& p : m.triangle_part_ids) p = id;
    meshes.push_back(std::move(m));
    types.push_back(type);
    return id;
  }
  void upload(OsmesaRenderer* r) const {
    for (const auto& m : meshes) r->addMesh(m);
    r->setPartTypes(types);
  }
};

TriangleMesh leafQuad(const Eigen::Vector3f& center, const Eigen::Vector3f& normal, float half) {
  const Eigen::Vector3f n = normal.normalized();
  const Eigen::Vector3f a = n.unitOrthogonal(), b = n.cross(a);
  TriangleMesh m;
  test::addQuad(&m, center - half * a - half * b, center + half * a - half * b, center + half * a + half * b,
                center - half * a + half * b, 0, {40, 140, 40});
  return m;
}

PinholeCameraParams camera(int w, int h) {
  PinholeCameraParams c;
  c.width_px = w;
  c.height_px = h;
  c.setHorizontalFov(70.0);
  return c;
}

// Brute force: per pixel, the first part hit among all meshes, and among fruit meshes only.
std::map<PartId, std::pair<int, int>> bruteVisibility(const TestScene& s, const PinholeCameraParams& c,
                                                      const Eigen::Isometry3d& pose) {
  std::map<PartId, std::pair<int, int>> out;  // id -> (visible, unoccluded)
  for (int v = 0; v < c.height_px; ++v) {
    for (int u = 0; u < c.width_px; ++u) {
      const Eigen::Vector3d d = pose.linear() * c.rayDirection(u, v);
      test::BruteHit all, fruit;
      for (const auto& m : s.meshes) {
        const auto h = test::bruteRaycast(m, pose.translation(), d);
        if (h.distance < all.distance) all = h;
        if (s.types[h.part] == PartType::kFruit && h.distance < fruit.distance) fruit = h;
      }
      if (fruit.part != kNoPart) ++out[fruit.part].second;
      if (all.part != kNoPart && s.types[all.part] == PartType::kFruit) ++out[all.part].first;
    }
  }
  return out;
}

// A random canopy: 20 fruit spheres, 60 leaf quads and a trunk in front of a camera at the origin.
TestScene randomCanopy(std::uint64_t seed) {
  Random rng(seed);
  TestScene s;
  for (int i = 0; i < 20; ++i) {
    s.add(test::uvSphere(Eigen::Vector3f(rng.uniform(4, 7), rng.uniform(-2, 2), rng.uniform(0.3, 2.3)),
                         rng.uniform(0.05, 0.2), 12, 0),
          PartType::kFruit);
  }
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3f n(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    s.add(leafQuad(Eigen::Vector3f(rng.uniform(2, 6), rng.uniform(-2, 2), rng.uniform(0.3, 2.3)), n, rng.uniform(0.1, 0.3)),
          PartType::kLeaf);
  }
  s.add(test::box({3.5f, -0.1f, 0}, {3.7f, 0.1f, 2.5f}, 0), PartType::kTrunk);
  return s;
}

TEST(Visibility, FruitBehindALeafIsReportedOccluded) {
  TestScene s;
  const PartId half_hidden = s.add(test::uvSphere({4, 0.0f, 1}, 0.3f, 32, 0), PartType::kFruit);
  const PartId hidden = s.add(test::uvSphere({4, 1.2f, 1}, 0.2f, 32, 0), PartType::kFruit);
  const PartId open = s.add(test::uvSphere({4, -1.2f, 1}, 0.2f, 32, 0), PartType::kFruit);
  s.add(leafQuad({3, 0.9f, 1}, {1, 0, 0}, 0.4f), PartType::kLeaf);   // covers `hidden` (its shadow at x = 3)
  s.add(leafQuad({3, 0.25f, 1}, {1, 0, 0}, 0.25f), PartType::kLeaf);  // covers the left half of `half_hidden`
  OsmesaRenderer r;
  s.upload(&r);
  const PinholeCameraParams c = camera(200, 120);
  const auto pose = lookAt({0, 0, 1}, {4, 0, 1});
  const auto vis = computeVisibility(&r, c, pose, RenderRequest::maskOf(PartType::kFruit));
  ASSERT_EQ(vis.size(), 3u);
  std::map<PartId, PartVisibility> by_id;
  for (const auto& p : vis) by_id[p.part_id] = p;
  EXPECT_EQ(by_id[hidden].visible_px, 0);
  EXPECT_GT(by_id[hidden].unoccluded_px, 100);
  EXPECT_EQ(by_id[hidden].visible_fraction, 0.0);
  EXPECT_EQ(by_id[open].visible_fraction, 1.0);
  EXPECT_GT(by_id[half_hidden].visible_fraction, 0.2);
  EXPECT_LT(by_id[half_hidden].visible_fraction, 0.8);
  EXPECT_NEAR(by_id[open].mean_depth_m, 3.8, 0.1);
  const auto truth = bruteVisibility(s, c, pose);
  for (const auto& p : vis) {
    EXPECT_NEAR(p.visible_px, truth.at(p.part_id).first, 2) << p.part_id;
    EXPECT_NEAR(p.unoccluded_px, truth.at(p.part_id).second, 2) << p.part_id;
  }
}

TEST(Visibility, RandomCanopyMatchesBruteForceRayCasting) {
  const TestScene s = randomCanopy(2024);
  OsmesaRenderer r;
  s.upload(&r);
  const PinholeCameraParams c = camera(160, 120);
  const auto pose = lookAt({0, 0, 1.3}, {5, 0, 1.2});
  const auto vis = computeVisibility(&r, c, pose, RenderRequest::maskOf(PartType::kFruit));
  const auto truth = bruteVisibility(s, c, pose);
  ASSERT_EQ(vis.size(), truth.size());
  int occluded = 0, partly = 0;
  for (const auto& p : vis) {
    ASSERT_TRUE(truth.count(p.part_id)) << p.part_id;
    EXPECT_EQ(s.types[p.part_id], PartType::kFruit);
    EXPECT_NEAR(p.visible_px, truth.at(p.part_id).first, 2) << p.part_id;
    EXPECT_NEAR(p.unoccluded_px, truth.at(p.part_id).second, 2) << p.part_id;
    occluded += p.visible_px == 0;
    partly += p.visible_fraction > 0.05 && p.visible_fraction < 0.95;
  }
  // The scene is dense enough that the test exercises occlusion, not just open view.
  EXPECT_GT(occluded + partly, 3);
}

TEST(Visibility, TypeMaskedPassDrawsOnlyThoseTrianglesAndMatchesTheDiscardingPass) {
  const TestScene s = randomCanopy(7);
  // Types known before upload: per-type triangle groups. Types set after upload (TestScene::upload):
  // the groups are stale and the pass discards other types in the fragment shader instead.
  // No thinned LODs: they too need the types at upload, and would differ between the two.
  RendererParams params;
  params.thinned_lods.clear();
  OsmesaRenderer grouped(params), discarding(params);
  grouped.setPartTypes(s.types);
  for (const auto& m : s.meshes) grouped.addMesh(m);
  s.upload(&discarding);
  std::size_t fruit_triangles = 0, all_triangles = 0;
  for (const auto& m : s.meshes) {
    all_triangles += m.triangleCount();
    if (s.types[m.triangle_part_ids[0]] == PartType::kFruit) fruit_triangles += m.triangleCount();
  }
  const PinholeCameraParams c = camera(160, 120);
  RenderRequest fruit_only;
  fruit_only.rgb = false;
  fruit_only.part_type_mask = RenderRequest::maskOf(PartType::kFruit);
  // From far enough that every mesh is in view: the drawn counts are exact.
  const auto pose = lookAt({-8, 0, 1.3}, {5, 0, 1.2});
  const RenderedFrame a = grouped.render(c, pose, fruit_only), b = discarding.render(c, pose, fruit_only);
  EXPECT_EQ(a.stats.triangles_drawn, fruit_triangles);
  EXPECT_EQ(b.stats.triangles_drawn, all_triangles);
  EXPECT_EQ(a.instance, b.instance);
  EXPECT_EQ(a.depth_m.size(), b.depth_m.size());
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    ASSERT_TRUE(a.depth_m[i] == b.depth_m[i] || (std::isnan(a.depth_m[i]) && std::isnan(b.depth_m[i]))) << i;
  }
  int fruit_px = 0;
  for (PartId id : a.instance) {
    if (id == kNoPart) continue;
    ++fruit_px;
    EXPECT_EQ(s.types[id], PartType::kFruit);
  }
  EXPECT_GT(fruit_px, 50);
  // Unmasked, both draw everything alike.
  EXPECT_EQ(grouped.render(c, pose).instance, discarding.render(c, pose).instance);
}

TEST(Visibility, FromAnAlreadyRenderedFrameEqualsTheTwoPassMeasurement) {
  const TestScene s = randomCanopy(2024);
  OsmesaRenderer r;
  r.setPartTypes(s.types);
  for (const auto& m : s.meshes) r.addMesh(m);
  PinholeCameraParams c = camera(160, 120);
  c.near_m = 0.3;
  c.far_m = 5.0;  // depth validity shorter than the canopy: counts must not depend on it
  const auto pose = lookAt({0, 0, 1.3}, {5, 0, 1.2});
  const std::uint32_t fruit = RenderRequest::maskOf(PartType::kFruit);
  RenderRequest dataset_frame;
  dataset_frame.full_detail = true;
  const RenderedFrame frame = r.render(c, pose, dataset_frame);
  const auto two_pass = computeVisibility(&r, c, pose, fruit);
  const auto one_pass = computeVisibility(&r, c, pose, fruit, frame);
  ASSERT_EQ(one_pass.size(), two_pass.size());
  int partly = 0;
  for (std::size_t i = 0; i < one_pass.size(); ++i) {
    const PartVisibility &a = one_pass[i], &b = two_pass[i];
    EXPECT_EQ(a.part_id, b.part_id);
    EXPECT_EQ(a.visible_px, b.visible_px);
    EXPECT_EQ(a.unoccluded_px, b.unoccluded_px);
    EXPECT_EQ(a.visible_fraction, b.visible_fraction);
    EXPECT_EQ(a.bbox_min_u, b.bbox_min_u);
    EXPECT_EQ(a.bbox_max_v, b.bbox_max_v);
    partly += a.visible_fraction > 0.05 && a.visible_fraction < 0.95;
  }
  EXPECT_GT(partly, 0);
  EXPECT_THROW(computeVisibility(&r, camera(80, 60), pose, fruit, frame), std::invalid_argument);
}

std::string tempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("agri_fly_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(DatasetWriter, WritesCocoAnnotationsConsistentWithTheImages) {
  TestScene s;
  s.add(test::horizontalPlane(0.0f, 40.0f, 0), PartType::kGround);
  const PartId fruit = s.add(test::uvSphere({4, 0.2f, 1}, 0.3f, 32, 0), PartType::kFruit);
  const PartId leaf = s.add(leafQuad({3, 0.45f, 1}, {1, 0, 0}, 0.2f), PartType::kLeaf);
  const PartId trunk = s.add(test::box({5, -1.0f, 0}, {5.3f, -0.7f, 2.5f}, 0), PartType::kTrunk);
  OsmesaRenderer r;
  s.upload(&r);
  const PinholeCameraParams c = camera(128, 96);
  const auto pose = lookAt({0, 0, 1}, {4, 0, 1});
  const RenderedFrame frame = r.render(c, pose);
  const auto vis = computeVisibility(&r, c, pose, RenderRequest::maskOf(PartType::kFruit));
  std::unordered_map<PartId, double> fractions;
  for (const auto& p : vis) fractions[p.part_id] = p.visible_fraction;

  const std::string dir = tempDir("coco");
  {
    DatasetWriterParams with_leaves;
    with_leaves.annotate = {"fruit", "trunk", "leaf"};
    DatasetWriter writer(dir, [&](PartId id) -> std::string {
      switch (s.types.at(id)) {
        case PartType::kFruit: return "almond";
        case PartType::kLeaf: return "leaf";
        case PartType::kTrunk: return "trunk";
        default: return "";
      }
    }, with_leaves);
    EXPECT_EQ(writer.addFrame("left", 1500000000, c, pose, frame, fractions), "images/left_1500000000.png");
    writer.addFrame("left", 1833333333, c, pose, frame, fractions);
    EXPECT_EQ(writer.frameCount(), 2u);
    EXPECT_EQ(writer.annotationCount(), 6u);  // fruit, leaf, trunk twice; the ground is not annotated
    writer.flush();
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  std::ifstream in(dir + "/annotations.json");
  const nlohmann::json coco = nlohmann::json::parse(in);
  ASSERT_EQ(coco["images"].size(), 2u);
  ASSERT_EQ(coco["annotations"].size(), 6u);
  std::map<std::string, int> category_ids;
  for (const auto& cat : coco["categories"]) category_ids[cat["name"]] = cat["id"];
  EXPECT_TRUE(category_ids.count("branch"));  // listed even when absent from the images

  const cv::Mat rgb = cv::imread(dir + "/images/left_1500000000.png", cv::IMREAD_COLOR);
  const cv::Mat depth = cv::imread(dir + "/depth/left_1500000000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread(dir + "/instance/left_1500000000.png", cv::IMREAD_COLOR);
  ASSERT_EQ(rgb.cols, 128);
  ASSERT_EQ(depth.type(), CV_16UC1);
  for (int v = 0; v < 96; ++v) {
    for (int u = 0; u < 128; ++u) {
      const std::size_t i = frame.index(u, v);
      const cv::Vec3b px = ids.at<cv::Vec3b>(v, u);  // BGR
      EXPECT_EQ(static_cast<PartId>(px[2] + 256 * px[1] + 65536 * px[0]), frame.instance[i]);
      const cv::Vec3b color = rgb.at<cv::Vec3b>(v, u);
      EXPECT_EQ(color[2], frame.rgb[3 * i]);
      const float z = frame.depth_m[i];
      const int mm = depth.at<std::uint16_t>(v, u);
      if (!std::isfinite(z)) {
        EXPECT_EQ(mm, 0);
      } else {
        EXPECT_NEAR(mm, z * 1000.0, 0.5001);
      }
    }
  }
  for (const auto& a : coco["annotations"]) {
    if (a["image_id"] != 1) continue;
    const PartId id = a["attributes"]["part_id"];
    // RLE (column-major, alternating background/foreground runs) decodes to exactly the part's pixels.
    std::vector<std::uint8_t> mask;
    bool on = false;
    for (std::uint32_t run : a["segmentation"]["counts"]) {
      mask.insert(mask.end(), run, on ? 1 : 0);
      on = !on;
    }
    ASSERT_EQ(mask.size(), 128u * 96u);
    int area = 0, min_u = 1 << 20, max_u = -1, min_v = 1 << 20, max_v = -1;
    for (int u = 0; u < 128; ++u) {
      for (int v = 0; v < 96; ++v) {
        const bool mine = frame.instance[frame.index(u, v)] == id;
        EXPECT_EQ(mask[u * 96 + v] == 1, mine);
        if (!mine) continue;
        ++area;
        min_u = std::min(min_u, u);
        max_u = std::max(max_u, u);
        min_v = std::min(min_v, v);
        max_v = std::max(max_v, v);
      }
    }
    EXPECT_EQ(a["area"], area);
    EXPECT_EQ(a["bbox"], nlohmann::json({min_u, min_v, max_u - min_u + 1, max_v - min_v + 1}));
    EXPECT_EQ(a["iscrowd"], 0);
    if (id == fruit) {
      EXPECT_EQ(a["category_id"], category_ids["almond"]);
      EXPECT_NEAR(a["attributes"]["visibility"].get<double>(), fractions[fruit], 1e-12);
      EXPECT_LT(a["attributes"]["visibility"].get<double>(), 1.0);
    } else {
      EXPECT_FALSE(a["attributes"].contains("visibility"));
      EXPECT_EQ(a["category_id"], category_ids[id == leaf ? "leaf" : "trunk"]);
      EXPECT_TRUE(id == leaf || id == trunk);
    }
  }
  std::ifstream poses_in(dir + "/camera_poses.json");
  const nlohmann::json poses = nlohmann::json::parse(poses_in);
  ASSERT_EQ(poses["frames"].size(), 2u);
  EXPECT_NEAR(poses["frames"][0]["pose"]["position_m"][2].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(poses["frames"][0]["intrinsics"]["fx"].get<double>(), c.fx_px, 1e-12);
  std::filesystem::remove_all(dir);
}

std::map<std::string, std::string> filesUnder(const std::string& dir) {
  std::map<std::string, std::string> out;  // relative path -> bytes
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    out[std::filesystem::relative(e.path(), dir).string()] =
        std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  return out;
}

TEST(DatasetWriter, BackgroundWriterWritesExactlyTheFilesOfTheSynchronousOne) {
  const TestScene s = randomCanopy(11);
  OsmesaRenderer r;
  s.upload(&r);
  const PinholeCameraParams c = camera(96, 72);
  auto category = [&s](PartId id) -> std::string {
    return s.types.at(id) == PartType::kFruit ? "almond" : s.types.at(id) == PartType::kLeaf ? "leaf" : "";
  };
  DatasetWriterParams sync_params, async_params;
  sync_params.max_queued_frames = 0;
  async_params.max_queued_frames = 2;  // smaller than the frame count: addFrame has to wait
  async_params.annotate = sync_params.annotate = {"fruit", "leaf"};
  const std::string sync_dir = tempDir("sync"), async_dir = tempDir("async");
  {
    DatasetWriter sync_writer(sync_dir, category, sync_params), async_writer(async_dir, category, async_params);
    for (int k = 0; k < 7; ++k) {
      const auto pose = lookAt({0.2 * k, 0.1 * k, 1.3}, {5, 0, 1.2});
      RenderedFrame frame = r.render(c, pose);
      std::unordered_map<PartId, double> fractions;
      for (const auto& p : computeVisibility(&r, c, pose, RenderRequest::maskOf(PartType::kFruit), frame)) {
        fractions[p.part_id] = p.visible_fraction;
      }
      const std::int64_t stamp = 1000000 * (k + 1);
      const std::string written = sync_writer.addFrame("left", stamp, c, pose, frame, fractions);
      EXPECT_EQ(async_writer.addFrame("left", stamp, c, pose, std::move(frame), std::move(fractions)), written);
    }
    EXPECT_EQ(async_writer.frameCount(), 7u);  // waits for the queue
    EXPECT_EQ(async_writer.annotationCount(), sync_writer.annotationCount());
    EXPECT_GT(async_writer.annotationCount(), 20u);
  }  // both close: the JSON is rewritten once more
  const auto sync_files = filesUnder(sync_dir), async_files = filesUnder(async_dir);
  EXPECT_EQ(sync_files.size(), 7u * 3u + 3u);  // rgb, depth, instance per frame + JSON lines + 2 JSON
  ASSERT_EQ(sync_files.size(), async_files.size());
  for (const auto& kv : sync_files) {
    ASSERT_TRUE(async_files.count(kv.first)) << kv.first;
    EXPECT_TRUE(async_files.at(kv.first) == kv.second) << kv.first << " differs";
  }
  std::filesystem::remove_all(sync_dir);
  std::filesystem::remove_all(async_dir);
}

TEST(DatasetWriter, ABackgroundWriteFailureIsReportedByTheNextCall) {
  const std::string dir = tempDir("async_fail");
  RenderedFrame frame;
  frame.width_px = 8;
  frame.height_px = 6;
  frame.rgb.assign(8 * 6 * 3, 100);
  frame.instance.assign(8 * 6, 1);
  DatasetWriter w(dir, [](PartId) { return std::string("almond"); });
  w.addFrame("c", 1, PinholeCameraParams(), Eigen::Isometry3d::Identity(), frame, {});
  w.flush();
  // A file where the images folder was: the next frame's RGB PNG cannot be written.
  std::filesystem::remove_all(dir + "/images");
  std::ofstream(dir + "/images") << "not a folder";
  w.addFrame("c", 2, PinholeCameraParams(), Eigen::Isometry3d::Identity(), frame, {});
  try {
    w.flush();
    ADD_FAILURE() << "the failed write was not reported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c_2.png"), std::string::npos) << e.what();
  }
  EXPECT_EQ(w.frameCount(), 1u);  // the failed frame is not in the annotations
  EXPECT_NO_THROW(w.flush());     // reported once
  std::filesystem::remove(dir + "/images");
  std::filesystem::create_directories(dir + "/images");
  w.addFrame("c", 3, PinholeCameraParams(), Eigen::Isometry3d::Identity(), frame, {});
  w.close();
  EXPECT_EQ(w.frameCount(), 2u);
  EXPECT_THROW(w.addFrame("c", 4, PinholeCameraParams(), Eigen::Isometry3d::Identity(), frame, {}), std::runtime_error);
  // Frame 1's image went with the deleted directory: the merge keeps only frame 3, whose files exist.
  std::ifstream in(dir + "/annotations.json");
  const nlohmann::json images = nlohmann::json::parse(in)["images"];
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0]["file_name"], "images/c_3.png");
  std::filesystem::remove_all(dir);
}

TEST(DatasetWriter, FailuresAreErrorsAndLeaveNoPartialFiles) {
  EXPECT_THROW(DatasetWriter("/proc/agri_fly_cannot_exist", [](PartId) { return std::string("x"); }), std::runtime_error);
  DatasetWriterParams bad;
  bad.min_visible_px = 0;
  EXPECT_THROW(DatasetWriter(tempDir("bad"), [](PartId) { return std::string("x"); }, bad), std::runtime_error);
  const std::string dir = tempDir("atomic");
  RenderedFrame no_rgb;
  no_rgb.width_px = 4;
  no_rgb.height_px = 4;
  no_rgb.instance.assign(16, 0);
  DatasetWriter w(dir, [](PartId) { return std::string("x"); });
  EXPECT_THROW(w.addFrame("c", 0, PinholeCameraParams(), Eigen::Isometry3d::Identity(), no_rgb, {}), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace agri_fly
