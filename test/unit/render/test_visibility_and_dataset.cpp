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
  Random rng(2024);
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
    DatasetWriter writer(dir, [&](PartId id) -> std::string {
      switch (s.types.at(id)) {
        case PartType::kFruit: return "almond";
        case PartType::kLeaf: return "leaf";
        case PartType::kTrunk: return "trunk";
        default: return "";
      }
    });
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
      if (std::isnan(z)) {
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

TEST(DatasetWriter, FailuresAreErrorsAndLeaveNoPartialFiles) {
  EXPECT_THROW(DatasetWriter("/proc/agri_fly_cannot_exist", [](PartId) { return std::string("x"); }), std::runtime_error);
  DatasetWriterParams bad;
  bad.min_visible_px = 0;
  EXPECT_THROW(DatasetWriter(tempDir("bad"), [](PartId) { return std::string("x"); }, bad), std::runtime_error);
  const std::string dir = tempDir("atomic");
  std::filesystem::create_directories(dir);
  EXPECT_THROW(writeFileAtomically(dir + "/missing_subdir/file.json", "{}"), std::runtime_error);
  writeFileAtomically(dir + "/ok.json", "{}");
  std::ifstream in(dir + "/ok.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{}");
  EXPECT_FALSE(std::filesystem::exists(dir + "/ok.json.tmp"));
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
