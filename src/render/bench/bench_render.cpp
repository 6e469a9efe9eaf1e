// Render benchmark: frames/s of the front depth+RGB camera flying a corridor under the canopy of
// almond_orchard (or, without the scene module / species files, a synthetic orchard of the same
// layout), of the side data cameras, and triangles drawn per frame with and without culling + LOD.
// Usage: bench_render [--scene NAME|PATH] [--frames N] [--synthetic] [--no-instance] [--config cameras.yaml]
//        [--dump-depth FILE]   (front depth frames along the corridor for scripts/bench_planner)
//        [--front-only]        (only the front camera with culling + LOD)
//        [--dataset-only]      (only the side camera's dataset frames: render + visibility + writer)
//        [--census]            (triangles per scene LOD and part type)
//        [--dump-rgb PREFIX]   (front RGB frames along the corridor as PREFIX<i>.png, then exit)
//        [--shadow-map PX]     (the sun's shadow map size, overriding the config; 0: no shadows)
//        [--ambient-occlusion 0|1], [--sky-model 0|1]  (override the config's)
//        [--wind SPEED]        (the canopy sways in a wind of SPEED m/s at the canopy top, across
//                               the rows, 30 % turbulence: the vertex shader's rig, per-frame motion)
//        [--effects PRESET]    (only the front camera's depth, then PRESET's sensor effects on each frame;
//                               with --dump-depth, the frames are written after the effects)
// Per camera it prints the mean wall time of the renderer's phases (RenderStats) and the process
// CPU time per frame, which other load on the machine inflates less than frames/s.
// The last line is "bench_render: <fps> fps" (front camera, depth + RGB + instance, culling + LOD on).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <ctime>
#include <filesystem>
#include <unistd.h>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "agri_fly/common/random.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/render/camera_config.h"
#include "agri_fly/render/dataset_writer.h"
#include "agri_fly/render/visibility.h"
#include "agri_fly/render/osmesa_renderer.h"
#include "agri_fly/render/sensor_effects.h"
#ifdef AGRI_FLY_RENDER_WITH_SCENE
#include "agri_fly/plants/plant_factory.h"
#include "agri_fly/render/scene_adapter.h"
#include "agri_fly/scene/scene.h"
#include "agri_fly/scene/sky_view.h"
#endif
#ifdef AGRI_FLY_RENDER_WITH_SWAY
#include "agri_fly/render/sway_rig.h"
#endif

namespace {

using namespace agri_fly;

// A stand-in tree: a trunk box and `leaves` random quads in an ellipsoidal crown, all one chunk,
// with a coarse LOD of a fifth of the leaves (same ids).
void addSyntheticTree(OsmesaRenderer* r, const Eigen::Vector3f& base, int leaves, PartId* next_id, Random* rng,
                      std::vector<PartType>* types) {
  std::vector<TriangleMesh> lods(2);
  auto quad = [](TriangleMesh* m, const Eigen::Vector3f& c, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                 PartId id, Rgb8 color) {
    const int v0 = static_cast<int>(m->vertices_m.size());
    const Eigen::Vector3f n = a.cross(b).normalized();
    const Eigen::Vector3f corners[4] = {c - a - b, c + a - b, c + a + b, c - a + b};
    for (const auto& p : corners) {
      m->vertices_m.push_back(p);
      m->normals.push_back(n);
      m->colors.push_back(color);
    }
    m->triangles.emplace_back(v0, v0 + 1, v0 + 2);
    m->triangles.emplace_back(v0, v0 + 2, v0 + 3);
    m->triangle_part_ids.push_back(id);
    m->triangle_part_ids.push_back(id);
  };
  const PartId trunk = (*next_id)++;
  types->push_back(PartType::kTrunk);
  for (auto& m : lods) {
    for (int side = 0; side < 4; ++side) {
      const float ang = side * 1.5707963f;
      const Eigen::Vector3f out(std::cos(ang), std::sin(ang), 0);
      quad(&m, base + 0.12f * out + Eigen::Vector3f(0, 0, 1.2f), Eigen::Vector3f(-out.y(), out.x(), 0) * 0.12f,
           Eigen::Vector3f(0, 0, 1.2f), trunk, {110, 90, 70});
    }
  }
  for (int i = 0; i < leaves; ++i) {
    const PartId id = (*next_id)++;
    const bool fruit = i % 25 == 0;
    types->push_back(fruit ? PartType::kFruit : PartType::kLeaf);
    Eigen::Vector3f p(rng->gaussian(1.0), rng->gaussian(1.0), rng->gaussian(0.6));
    p = base + Eigen::Vector3f(2.2f * std::tanh(p.x()), 2.2f * std::tanh(p.y()), 3.2f + 1.3f * std::tanh(p.z()));
    const Eigen::Vector3f a = rng->gaussian3(1.0).normalized().cast<float>() * 0.04f;
    const Eigen::Vector3f b = a.cross(rng->gaussian3(1.0).cast<float>()).normalized() * 0.02f;
    const Rgb8 color = fruit ? Rgb8{150, 120, 70} : Rgb8{60, 120, 50};
    quad(&lods[0], p, a, b, id, color);
    if (i % 5 == 0) quad(&lods[1], p, 2.2f * a, 2.2f * b, id, color);
  }
  Eigen::AlignedBox3f bounds = lods[0].bounds();
  r->addChunk(bounds, lods, {25.0f, 1e9f});
}

struct Figures {
  double fps = 0.0;
  double triangles_per_frame = 0.0;
  double chunks_per_frame = 0.0;
  double cpu_ms_per_frame = 0.0;   // process CPU time (all threads) per frame
  double main_cpu_ms_per_frame = 0.0;  // of the calling thread; the rest is llvmpipe's rasteriser threads
  double motion_cpu_ms_per_frame = 0.0;  // of the calling thread in the moving parts' update (--wind)
  RenderStats phases;             // mean per frame of the timed phases [s]
};

double cpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// "cull 0.3 draw 20.1 finish 30.2 readback 3.1 post 1.2 ms" (mean wall time per frame).
std::string phaseText(const RenderStats& p) {
  char text[200];
  std::snprintf(text, sizeof(text), "cull %.1f, draw %.1f (%.1f CPU), finish %.1f, readback %.1f, post %.1f ms",
                1e3 * p.cull_s, 1e3 * p.draw_s, 1e3 * p.draw_cpu_s, 1e3 * p.finish_s, 1e3 * p.readback_s,
                1e3 * p.post_s);
  return text;
}

// "45.1 ms (calling thread 20.3, rasteriser threads 24.8)".
std::string cpuText(const Figures& f) {
  char text[120];
  std::snprintf(text, sizeof(text), "%.1f ms (calling thread %.1f, rasteriser threads %.1f)", f.cpu_ms_per_frame,
                f.main_cpu_ms_per_frame, f.cpu_ms_per_frame - f.main_cpu_ms_per_frame);
  return text;
}

// Called before each frame i with the renderer, the camera and its pose: the moving parts' update
// (or nothing).
using FrameHook = std::function<void(OsmesaRenderer*, int, const PinholeCameraParams&, const Eigen::Isometry3d&)>;

// `exposure`: the camera's exposure (its automatic loop runs frame by frame, as in the node).
Figures fly(OsmesaRenderer* r, const PinholeCameraParams& cam, const Eigen::Isometry3d& base_T_optical,
            const RenderRequest& request, int frames, double corridor_y, double x0, double x1,
            const FrameHook& before_frame = nullptr, const ExposureParams& exposure = ExposureParams()) {
  AutoExposure loop(exposure);
  RenderRequest exposed = request;
  Figures f;
  std::size_t triangles = 0, chunks = 0;
  const double cpu_start = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID), main_cpu_start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(x0 + (x1 - x0) * i / std::max(1, frames - 1), corridor_y, 2.0);
    const Eigen::Isometry3d world_T_optical = world_T_base * base_T_optical;
    if (before_frame) {
      const double motion_start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
      before_frame(r, i, cam, world_T_optical);
      f.motion_cpu_ms_per_frame += 1e3 * (cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - motion_start) / frames;
    }
    exposed.exposure = loop.gain();
    const RenderedFrame frame = r->render(cam, world_T_optical, exposed);
    if (exposed.rgb) loop.update(frame.rgb, frame.width_px, frame.height_px);
    triangles += frame.stats.triangles_drawn;
    chunks += frame.stats.chunks_drawn;
    f.phases.cull_s += frame.stats.cull_s / frames;
    f.phases.draw_s += frame.stats.draw_s / frames;
    f.phases.draw_cpu_s += frame.stats.draw_cpu_s / frames;
    f.phases.finish_s += frame.stats.finish_s / frames;
    f.phases.readback_s += frame.stats.readback_s / frames;
    f.phases.post_s += frame.stats.post_s / frames;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  f.cpu_ms_per_frame = 1e3 * (cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu_start) / frames;
  f.main_cpu_ms_per_frame = 1e3 * (cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - main_cpu_start) / frames;
  f.fps = frames / seconds;
  f.triangles_per_frame = static_cast<double>(triangles) / frames;
  f.chunks_per_frame = static_cast<double>(chunks) / frames;
  return f;
}

// What a dataset camera frame costs the render thread in the renderer node: the full-detail
// render, the fruit visibility and handing the frame to the dataset writer. `one_pass`: the
// visibility reuses the frame (one extra fruit-only pass) and the writer encodes on its
// background thread; otherwise two extra passes and synchronous PNG writing (the previous way).
// Returns ms per frame on the calling thread (wall), including the writer's final drain.
double datasetFrames(OsmesaRenderer* r, const CameraConfig& cam, int frames, double corridor_y, double x0, double x1,
                     bool one_pass, double* render_thread_ms) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("agri_fly_bench_render_" + std::to_string(::getpid()) + (one_pass ? "_a" : "_s"))).string();
  DatasetWriterParams params;
  params.max_queued_frames = one_pass ? 4 : 0;
  const auto start = std::chrono::steady_clock::now();
  double handed_over_s = 0.0;
  {
    DatasetWriter writer(dir, [](PartId id) { return id == kNoPart ? std::string() : std::string("part"); }, params);
    RenderRequest request;
    request.full_detail = true;
    const std::uint32_t fruit = RenderRequest::maskOf(PartType::kFruit);
    for (int i = 0; i < frames; ++i) {
      Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
      world_T_base.translation() = Eigen::Vector3d(x0 + (x1 - x0) * i / std::max(1, frames - 1), corridor_y, 2.0);
      const Eigen::Isometry3d pose = world_T_base * cam.baseToOptical();
      RenderedFrame frame = r->render(cam.intrinsics, pose, request);
      const auto vis = one_pass ? computeVisibility(r, cam.intrinsics, pose, fruit, frame)
                                : computeVisibility(r, cam.intrinsics, pose, fruit);
      std::unordered_map<PartId, double> fractions;
      for (const auto& v : vis) fractions[v.part_id] = v.visible_fraction;
      writer.addFrame(cam.intrinsics.name, i, cam.intrinsics, pose, std::move(frame), std::move(fractions));
    }
    handed_over_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    writer.close();
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove_all(dir);
  *render_thread_ms = 1e3 * handed_over_s / frames;
  return 1e3 * total_s / frames;
}

// Thread CPU time [ms per frame] of applySensorEffects on the front camera's depth frames along the
// corridor (rendered once, outside the timing), and the fraction of pixels it leaves as NaN.
double effectsMsPerFrame(OsmesaRenderer* r, const PinholeCameraParams& cam, const Eigen::Isometry3d& base_T_optical,
                         const SensorEffectsParams& effects, int frames, double corridor_y, double x0, double x1,
                         double* nan_fraction) {
  RenderRequest request;
  request.rgb = false;
  request.instance = false;
  std::vector<RenderedFrame> rendered;
  for (int i = 0; i < frames; ++i) {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(x0 + (x1 - x0) * i / std::max(1, frames - 1), corridor_y, 2.0);
    rendered.push_back(r->render(cam, world_T_base * base_T_optical, request));
  }
  std::size_t nans = 0, pixels = 0;
  double cpu_s = 0.0;
  for (int i = 0; i < frames; ++i) {
    RenderedFrame frame = rendered[i];
    const double start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    applySensorEffects(effects, cam, static_cast<std::uint64_t>(i + 1), &frame);
    cpu_s += cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - start;
    for (float z : frame.depth_m) nans += std::isnan(z) ? 1 : 0;
    pixels += frame.depth_m.size();
  }
  *nan_fraction = pixels ? static_cast<double>(nans) / pixels : 0.0;
  return 1e3 * cpu_s / frames;
}

// Writes the front camera's depth along the corridor for the planner benchmark: "AFDEPTH1", then
// int32 width, height, count, float64 fx, fy, cx, cy, then count frames of width*height float32
// metres (NaN = no return), row-major.
bool dumpDepthFrames(OsmesaRenderer* r, const PinholeCameraParams& cam, const Eigen::Isometry3d& base_T_optical,
                     int frames, double corridor_y, double x0, double x1, const SensorEffectsParams* effects,
                     const std::string& path) {
  std::FILE* f = std::fopen((path + ".tmp").c_str(), "wb");
  if (!f) return false;
  const std::int32_t header[3] = {cam.width_px, cam.height_px, frames};
  const double k[4] = {cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px};
  bool ok = std::fwrite("AFDEPTH1", 1, 8, f) == 8 && std::fwrite(header, sizeof(header), 1, f) == 1 &&
            std::fwrite(k, sizeof(k), 1, f) == 1;
  RenderRequest request;
  request.rgb = false;
  request.instance = false;
  for (int i = 0; i < frames && ok; ++i) {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(x0 + (x1 - x0) * i / std::max(1, frames - 1), corridor_y, 2.0);
    RenderedFrame frame = r->render(cam, world_T_base * base_T_optical, request);
    if (effects) applySensorEffects(*effects, cam, static_cast<std::uint64_t>(i + 1), &frame);
    ok = std::fwrite(frame.depth_m.data(), sizeof(float), frame.depth_m.size(), f) == frame.depth_m.size();
  }
  ok = std::fclose(f) == 0 && ok;
  return ok && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}

// Front RGB frames along the corridor, evenly from x0 to x1, as PNG (docs/renderer.md's images).
bool dumpRgbFrames(OsmesaRenderer* r, const PinholeCameraParams& cam, const Eigen::Isometry3d& base_T_optical,
                   int frames, double corridor_y, double x0, double x1, const std::string& prefix,
                   const ExposureParams& exposure) {
  RenderRequest request;
  request.depth = false;
  request.instance = false;
  AutoExposure loop(exposure);
  for (int i = 0; i < frames; ++i) {
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(x0 + (x1 - x0) * i / std::max(1, frames - 1), corridor_y, 2.0);
    request.exposure = loop.gain();
    const RenderedFrame frame = r->render(cam, world_T_base * base_T_optical, request);
    loop.update(frame.rgb, frame.width_px, frame.height_px);
    cv::Mat rgb(frame.height_px, frame.width_px, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data())), bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    if (!cv::imwrite(prefix + std::to_string(i) + ".png", bgr)) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene_name = "almond_orchard";
  int frames = 150;
  bool synthetic = false;
  bool instance = true;
  bool census = false;      // --census: triangles per scene LOD and part type
  bool front_only = false;  // --front-only: only the front camera with culling + LOD (quick iterations)
  bool dataset_only = false;  // --dataset-only: only the side dataset-frame figure (profiling the writer)
  std::string config_path = std::string(AGRI_FLY_SOURCE_DIR) + "/config/cameras.yaml";
  std::string dump_depth;  // --dump-depth: write front depth frames for scripts/bench_planner and exit
  std::string effects_preset;  // --effects: time this preset's sensor effects on the front depth and exit
  std::string dump_rgb;        // --dump-rgb: write front RGB frames and exit
  int shadow_map_px = -1;      // --shadow-map: overrides the config's shadow_map_size_px
  int ambient_occlusion = -1;  // --ambient-occlusion 0|1: overrides the config's ambient_occlusion
  int sky_model = -1;          // --sky-model 0|1: overrides the config's sky_model
  double wind_speed_mps = 0.0;  // --wind: the canopy sways (front camera figure)
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scene") && i + 1 < argc) {
      scene_name = argv[++i];
    } else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
      frames = std::max(2, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--synthetic")) {
      synthetic = true;
    } else if (!std::strcmp(argv[i], "--census")) {
      census = true;
    } else if (!std::strcmp(argv[i], "--front-only")) {
      front_only = true;
    } else if (!std::strcmp(argv[i], "--dataset-only")) {
      dataset_only = front_only = true;
    } else if (!std::strcmp(argv[i], "--no-instance")) {
      instance = false;
    } else if (!std::strcmp(argv[i], "--config") && i + 1 < argc) {
      config_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--dump-depth") && i + 1 < argc) {
      dump_depth = argv[++i];
    } else if (!std::strcmp(argv[i], "--dump-rgb") && i + 1 < argc) {
      dump_rgb = argv[++i];
      front_only = true;
    } else if (!std::strcmp(argv[i], "--shadow-map") && i + 1 < argc) {
      shadow_map_px = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--ambient-occlusion") && i + 1 < argc) {
      ambient_occlusion = std::atoi(argv[++i]) != 0;
    } else if (!std::strcmp(argv[i], "--sky-model") && i + 1 < argc) {
      sky_model = std::atoi(argv[++i]) != 0;
    } else if (!std::strcmp(argv[i], "--wind") && i + 1 < argc) {
      wind_speed_mps = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--effects") && i + 1 < argc) {
      effects_preset = argv[++i];
      front_only = true;
    } else {
      std::fprintf(stderr, "usage: %s [--scene NAME|PATH] [--frames N] [--synthetic] [--no-instance] [--config cameras.yaml] [--dump-depth FILE] [--front-only] [--dataset-only] [--census] [--wind SPEED] [--effects PRESET] [--dump-rgb PREFIX] [--shadow-map PX] [--ambient-occlusion 0|1] [--sky-model 0|1]\n", argv[0]);
      return 2;
    }
  }
  const std::string source_dir = AGRI_FLY_SOURCE_DIR;
  RendererConfig cfg;
  try {
    cfg = loadRendererConfig(YamlReader::fromFile(config_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  if (shadow_map_px >= 0) cfg.renderer.shadow_map_size_px = shadow_map_px;
  if (ambient_occlusion >= 0) cfg.renderer.ambient_occlusion = ambient_occlusion != 0;
  if (sky_model >= 0) cfg.renderer.sky_model = sky_model != 0;
  if (const std::string why = cfg.renderer.validate(); !why.empty()) {
    std::fprintf(stderr, "bench_render: --shadow-map: %s\n", why.c_str());
    return 2;
  }
  auto make = [&](bool culling_and_lod) {
    RendererParams p = cfg.renderer;
    p.frustum_culling = culling_and_lod;
    p.level_of_detail = culling_and_lod;
    return std::make_unique<OsmesaRenderer>(p);
  };
  std::unique_ptr<OsmesaRenderer> fast = make(true), slow = make(false);
#ifdef AGRI_FLY_RENDER_WITH_SWAY
  std::unique_ptr<CanopySway> sway;
  std::unique_ptr<SwayMotionForViews> sway_for_views;
  std::vector<std::size_t> plants_evaluated;
#endif
  FrameHook before_front_frame = nullptr;
  std::string what = "synthetic orchard (5 rows x 10 trees, 20k leaf quads each)";
  double corridor_y = 6.7 / 2, x0 = -2.0, x1 = 50.0;
#ifdef AGRI_FLY_RENDER_WITH_SCENE
  if (!synthetic) {
    try {
      PlantFactory factory(source_dir + "/models");
      Scene scene = Scene::load(scene_name, source_dir + "/scenes", factory);
      const auto upload_start = std::chrono::steady_clock::now();
      // One sky view field for both renderers (built here only with ambient occlusion).
      const std::shared_ptr<const SkyViewField> sky =
          cfg.renderer.ambient_occlusion ? std::make_shared<const SkyViewField>(scene) : nullptr;
      const std::size_t tris = uploadScene(scene, fast.get(), sky);
      std::printf("upload: %.2f s wall (ambient occlusion %s: the sky view field is built and baked in it)\n",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - upload_start).count(),
                  fast->params().ambient_occlusion ? "on" : "off");
      if (!front_only) uploadScene(scene, slow.get(), sky);
      if (census) {
        // Triangles per LOD and part type over all chunks: what a level of detail spends where.
        const std::vector<PartType> types = partTypeTable(scene);
        const char* names[kPartTypeCount] = {"ground", "trunk", "branch", "leaf", "fruit", "flower", "structure"};
        for (std::size_t lod = 0; lod < 4; ++lod) {
          std::size_t by_type[kPartTypeCount] = {0};
          bool any = false;
          for (const SceneChunk& c : scene.chunks()) {
            if (lod >= c.lods.size()) continue;
            any = true;
            for (PartId id : c.lods[lod].triangle_part_ids) ++by_type[id < types.size() ? static_cast<int>(types[id]) : 6];
          }
          if (!any) break;
          std::printf("census LOD%zu triangles:", lod);
          for (int k = 0; k < kPartTypeCount; ++k) std::printf(" %s %zu", names[k], by_type[k]);
          std::printf("\n");
        }
      }
#ifdef AGRI_FLY_RENDER_WITH_SWAY
      if (wind_speed_mps > 0.0) {
        WindParams wind;
        wind.speed_mps = wind_speed_mps;
        wind.direction_deg = 90.0;  // across the rows (they run along x)
        wind.turbulence_intensity = 0.3;
        wind.canopy_height_m = 4.0;
        const double start = cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
        sway = std::make_unique<CanopySway>(scene.parts(), SwayParams(), wind, 1);
        // Only the plants the front camera can show are evaluated (what the renderer node does).
        sway_for_views = std::make_unique<SwayMotionForViews>(*sway, scene.parts(), drawnPlantBounds(scene, *fast));
        const PartRigTable rig = swayRig(*sway);
        fast->setPartRig(rig);
        std::vector<float> bounds;
        for (PartId id = 1; id <= sway->partCount(); ++id) bounds.push_back(sway->maxDisplacementM(id));
        std::sort(bounds.begin(), bounds.end());
        std::printf("wind %.1f m/s: %zu moving modes, rig built in %.1f s; displacement bound median %.3f m, "
                    "99th percentile %.3f m, largest %.3f m\n",
                    wind_speed_mps, sway->modes().size(), cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - start,
                    bounds[bounds.size() / 2], bounds[bounds.size() * 99 / 100], bounds.back());
      }
#endif
      what = "scene " + scene_name + " (" + std::to_string(scene.plants().size()) + " plants, " +
             std::to_string(tris) + " full-detail triangles, " + std::to_string(scene.chunks().size()) + " chunks)";
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_render: cannot build scene '%s' (%s); using the synthetic orchard\n",
                   scene_name.c_str(), e.what());
      synthetic = true;
    }
  }
#else
  synthetic = true;
#endif
  if (synthetic) {
    for (OsmesaRenderer* r : {fast.get(), slow.get()}) {
      if (front_only && r == slow.get()) continue;
      Random rng(3);
      PartId next = 1;
      std::vector<PartType> types{PartType::kGround};
      for (int row = 0; row < 5; ++row)
        for (int k = 0; k < 10; ++k)
          addSyntheticTree(r, Eigen::Vector3f(5.5f * k, 6.7f * row, 0), 20000, &next, &rng, &types);
      r->setPartTypes(types);
    }
  }
  std::printf("machine: %s\n", fast->glDescription().c_str());
  std::printf("scene: %s, corridor y=%.2f m, z=2 m, x %.0f..%.0f m\n", what.c_str(), corridor_y, x0, x1);
  RenderRequest front_request;
  front_request.instance = instance;
  const CameraConfig* front = cfg.find("front");
  const CameraConfig* left = cfg.find("left");
  if (!front || !left) {
    std::fprintf(stderr, "config/cameras.yaml needs cameras 'front' and 'left'\n");
    return 1;
  }
  const SensorEffectsParams* effects = nullptr;
  if (!effects_preset.empty()) {
    const auto preset = cfg.effects_presets.find(effects_preset);
    if (preset == cfg.effects_presets.end()) {
      std::fprintf(stderr, "bench_render: %s has no effects preset '%s'\n", config_path.c_str(), effects_preset.c_str());
      return 1;
    }
    effects = &preset->second;
  }
#ifdef AGRI_FLY_RENDER_WITH_SWAY
  if (sway) {
    before_front_frame = [&sway_for_views, &plants_evaluated](OsmesaRenderer* r, int i, const PinholeCameraParams& cam,
                                                             const Eigen::Isometry3d& world_T_optical) {
      sway_for_views->apply(i / 30.0, {{cam, world_T_optical}}, r);  // the front camera's 30 Hz
      plants_evaluated.push_back(sway_for_views->plantsEvaluated());
    };
  }
#endif
  if (wind_speed_mps > 0.0 && !before_front_frame) {
    std::fprintf(stderr, "bench_render: --wind needs the scene and sway modules (and a scene, not --synthetic)\n");
    return 1;
  }
  if (!dump_depth.empty()) {
    // Only the depth frames for scripts/bench_planner (after the effects, if named): no timing.
    if (!dumpDepthFrames(fast.get(), front->intrinsics, front->baseToOptical(), frames, corridor_y, x0, x1, effects,
                         dump_depth)) {
      std::fprintf(stderr, "bench_render: cannot write %s\n", dump_depth.c_str());
      return 1;
    }
    std::printf("bench_render: %d front depth frames of %s written to %s\n", frames, what.c_str(), dump_depth.c_str());
    return 0;
  }
  if (!dump_rgb.empty()) {
    if (!dumpRgbFrames(fast.get(), front->intrinsics, front->baseToOptical(), frames, corridor_y, x0, x1, dump_rgb,
                       front->exposure)) {
      std::fprintf(stderr, "bench_render: cannot write %s*.png\n", dump_rgb.c_str());
      return 1;
    }
    std::printf("bench_render: %d front RGB frames of %s written to %s<i>.png\n", frames, what.c_str(), dump_rgb.c_str());
    return 0;
  }
  if (effects) {
    double nan_fraction = 0.0;
    const double ms = effectsMsPerFrame(fast.get(), front->intrinsics, front->baseToOptical(), *effects, frames,
                                        corridor_y, x0, x1, &nan_fraction);
    std::printf("bench_render: front %dx%d %s effects %.2f ms/frame (thread CPU), %.1f %% NaN pixels\n",
                front->intrinsics.width_px, front->intrinsics.height_px, effects_preset.c_str(), ms, 100.0 * nan_fraction);
    return 0;
  }
  if (cfg.renderer.shadow_map_size_px > 0) {  // drawn on the first colour frame
    Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
    world_T_base.translation() = Eigen::Vector3d(x0, corridor_y, 2.0);
    const RenderedFrame first = fast->render(front->intrinsics, world_T_base * front->baseToOptical());
    std::printf("shadow map %dx%d: drawn in %.2f s (once per scene)\n", cfg.renderer.shadow_map_size_px,
                cfg.renderer.shadow_map_size_px, first.stats.shadow_map_s);
  }
  // Warm-up: shader JIT and framebuffer allocation happen on the first frames.
  RenderRequest side_request;
  side_request.full_detail = left->full_detail;  // as the renderer node draws it (dataset cameras: full detail)
  fly(fast.get(), front->intrinsics, front->baseToOptical(), front_request, 3, corridor_y, x0, x1);
  if (!front_only) fly(fast.get(), left->intrinsics, left->baseToOptical(), side_request, 2, corridor_y, x0, x1);
  if (dataset_only) {
    double ms = 0.0;
    const double total = datasetFrames(fast.get(), *left, std::max(3, frames / 15), corridor_y, x0, x1, true, &ms);
    std::printf("side dataset frame: render thread %.0f ms, %.0f ms including the writer's drain\n", ms, total);
    return 0;
  }
  const Figures f = fly(fast.get(), front->intrinsics, front->baseToOptical(), front_request, frames, corridor_y, x0, x1,
                        before_front_frame, front->exposure);
  std::printf("front %dx%d depth+rgb%s, culling+LOD: %.1f fps, %.0f triangles/frame, %.1f chunks/frame\n",
              front->intrinsics.width_px, front->intrinsics.height_px, instance ? "+instance" : "", f.fps,
              f.triangles_per_frame, f.chunks_per_frame);
  std::printf("  front phases: %s\n  front CPU/frame: %s\n", phaseText(f.phases).c_str(), cpuText(f).c_str());
  if (before_front_frame) {
    double evaluated = 0.0;
    for (const std::size_t n : plants_evaluated) evaluated += static_cast<double>(n) / plants_evaluated.size();
    std::printf("  front moving parts' update (mode motions of the plants in view + upload): %.2f ms CPU/frame, "
                "%.1f of %zu plants evaluated a frame\n",
                f.motion_cpu_ms_per_frame, evaluated, sway_for_views ? sway_for_views->plantsMoving() : std::size_t{0});
  }
  if (!front_only) {
    const Figures f_slow = fly(slow.get(), front->intrinsics, front->baseToOptical(), front_request,
                               std::max(5, frames / 10), corridor_y, x0, x1);
    const Figures s = fly(fast.get(), left->intrinsics, left->baseToOptical(), side_request, std::max(5, frames / 5),
                          corridor_y, x0, x1);
    std::printf("front without culling or LOD: %.1f fps, %.0f triangles/frame\n", f_slow.fps, f_slow.triangles_per_frame);
    std::printf("side (left) %dx%d rgb+depth+instance, culling%s: %.1f fps, %.0f triangles/frame\n",
                left->intrinsics.width_px, left->intrinsics.height_px, side_request.full_detail ? ", full detail" : "+LOD",
                s.fps, s.triangles_per_frame);
    std::printf("  side phases: %s\n  side CPU/frame: %s\n", phaseText(s.phases).c_str(), cpuText(s).c_str());
    const int n = std::max(3, frames / 15);
    double before_ms = 0.0, after_ms = 0.0;
    const double before_total = datasetFrames(fast.get(), *left, n, corridor_y, x0, x1, false, &before_ms);
    const double after_total = datasetFrames(fast.get(), *left, n, corridor_y, x0, x1, true, &after_ms);
    std::printf("side dataset frame (render + fruit visibility + COCO writer), render thread: %.0f ms with "
                "two visibility passes and synchronous PNG writing; %.0f ms with the frame reused and the "
                "background writer (%.0f / %.0f ms per frame including the writer's drain)\n",
                before_ms, after_ms, before_total, after_total);
  }
  std::printf("bench_render: %.1f fps\n", f.fps);
  return 0;
}
