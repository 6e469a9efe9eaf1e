#include "agri_fly/render/dataset_writer.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "agri_fly/common/atomic_file.h"
#include "agri_fly/render/camera_model.h"
#include "agri_fly/render/osmesa_renderer.h"

namespace agri_fly {

namespace fs = std::filesystem;

std::string DatasetWriterParams::validate() const {
  if (min_visible_px < 1) return "min_visible_px must be >= 1";
  for (const auto& a : annotate) {
    if (a.empty()) return "annotate: names must not be empty";
  }
  if (max_queued_frames < 0) return "max_queued_frames must be >= 0";
  for (const auto& c : categories) {
    if (c.empty()) return "category names must not be empty";
  }
  return "";
}

namespace {

void writePngAtomically(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error("dataset: PNG encoding failed for " + path);
  writeFileAtomically(path, std::string(png.begin(), png.end()));
}

struct PartPixels {
  int count = 0;
  int min_u = std::numeric_limits<int>::max(), min_v = std::numeric_limits<int>::max(), max_u = -1, max_v = -1;
  std::vector<std::uint32_t> rle;  // alternating 0-run, 1-run, ... in column-major order
  std::size_t end = 0;             // column-major index just past the last pixel of the part
};

// One frame handed to the writer: everything addFrame was given, owned.
struct Job {
  std::string camera_name;
  std::int64_t stamp_ns = 0;
  PinholeCameraParams camera;
  Eigen::Isometry3d world_T_optical = Eigen::Isometry3d::Identity();
  RenderedFrame frame;
  std::unordered_map<PartId, double> visible_fraction;
};

std::string stemOf(const std::string& camera_name, std::int64_t stamp_ns) {
  return camera_name + "_" + std::to_string(stamp_ns);
}


bool isPlantOrgan(const std::string& category) {
  return category == "leaf" || category == "branch" || category == "trunk";
}

// Appends `line` (ending in '\n') to the file open as `fd` in one write where the kernel allows;
// a kill between two partial writes leaves a line without '\n', which repairDataset drops.
void appendLine(int fd, const std::string& line, const std::string& path) {
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("dataset: cannot append to " + path + ": " + std::strerror(errno));
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

const char* const kLines = "annotations.jsonl";
const char* const kImageDirs[] = {"images", "depth", "instance"};

// The files a line names, relative to the dataset dir (rgb first).
std::vector<std::string> filesOf(const nlohmann::json& image) {
  std::vector<std::string> files{image.at("file_name").get<std::string>()};
  for (const char* key : {"depth_file", "instance_file"}) {
    if (image.contains(key)) files.push_back(image[key].get<std::string>());
  }
  return files;
}

void renameOver(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("dataset: cannot rename " + tmp + " to " + path + ": " + reason);
  }
}

}  // namespace

DatasetRepair repairDataset(const std::string& dir) {
  DatasetRepair r;
  const std::string lines_path = dir + "/" + kLines;
  std::set<std::string> referenced;
  if (fs::exists(lines_path)) {
    // Pass 1: which lines are whole, readable and have their images; the last one per image wins.
    struct Line {
      bool keep = false;
      std::string file_name;
    };
    std::vector<Line> lines;
    std::map<std::string, std::size_t> last_of_file;
    {
      std::ifstream in(lines_path, std::ios::binary);
      if (!in) throw std::runtime_error("dataset: cannot read " + lines_path);
      std::string text;
      while (std::getline(in, text)) {
        Line l;
        const bool complete = !in.eof();  // getline stopped at '\n', not at the end of a cut file
        if (complete) {
          try {
            const nlohmann::json j = nlohmann::json::parse(text);
            const std::vector<std::string> files = filesOf(j.at("image"));
            l.file_name = files.front();
            l.keep = j.at("annotations").is_array() && j.contains("pose") &&
                     std::all_of(files.begin(), files.end(), [&](const std::string& f) { return fs::exists(dir + "/" + f); });
          } catch (const nlohmann::json::exception&) {
            l.keep = false;
          }
        }
        if (l.keep) last_of_file[l.file_name] = lines.size();
        lines.push_back(l);
      }
    }
    bool changed = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].keep && last_of_file[lines[i].file_name] != i) lines[i].keep = false;
      changed = changed || !lines[i].keep;
    }
    if (changed) {  // pass 2: copy the kept lines
      const std::string tmp = lines_path + ".tmp";
      {
        std::ifstream in(lines_path, std::ios::binary);
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("dataset: cannot open " + tmp + ": " + std::strerror(errno));
        std::string text;
        for (std::size_t i = 0; i < lines.size() && std::getline(in, text); ++i) {
          if (lines[i].keep) out << text << '\n';
        }
        out.flush();
        if (!out) throw std::runtime_error("dataset: cannot write " + tmp);
      }
      renameOver(tmp, lines_path);
    }
    std::ifstream in(lines_path, std::ios::binary);
    std::string text;
    while (std::getline(in, text)) {
      for (const std::string& f : filesOf(nlohmann::json::parse(text).at("image"))) referenced.insert(f);
      ++r.frames;
    }
    r.dropped_lines = lines.size() - r.frames;
  }
  // Images the lines do not name (written just before a kill), and temporary files.
  std::error_code ec;
  for (const char* sub : kImageDirs) {
    if (!fs::is_directory(dir + "/" + sub)) continue;
    for (const auto& e : fs::directory_iterator(dir + "/" + sub)) {
      const std::string rel = std::string(sub) + "/" + e.path().filename().string();
      if (e.is_regular_file() && !referenced.count(rel) && fs::remove(e.path(), ec)) ++r.removed_files;
    }
  }
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".tmp" && fs::remove(e.path(), ec)) ++r.removed_files;
    }
  }
  return r;
}

DatasetRepair mergeDataset(const std::string& dir, const std::vector<std::string>& categories_in) {
  const DatasetRepair r = repairDataset(dir);
  std::vector<std::string> categories = categories_in;
  auto category_id = [&categories](const std::string& name) {
    auto it = std::find(categories.begin(), categories.end(), name);
    if (it != categories.end()) return static_cast<int>(it - categories.begin()) + 1;
    categories.push_back(name);
    return static_cast<int>(categories.size());
  };
  // Streamed: annotations are most of the bytes and never held all at once. Keys in sorted order
  // (annotations, categories, images, info, licenses), as nlohmann::json::dump() orders them.
  const std::string path = dir + "/annotations.json", tmp = path + ".tmp";
  nlohmann::json images = nlohmann::json::array(), poses = nlohmann::json::array();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("dataset: cannot open " + tmp + ": " + std::strerror(errno));
    out << "{\"annotations\":[";
    std::ifstream in(dir + "/" + kLines, std::ios::binary);
    std::string text;
    std::size_t annotation_id = 1;
    while (std::getline(in, text)) {
      nlohmann::json line = nlohmann::json::parse(text);
      const std::size_t image_id = images.size() + 1;
      for (nlohmann::json& a : line["annotations"]) {
        a["id"] = annotation_id;
        a["image_id"] = image_id;
        a["category_id"] = category_id(a["category"].get<std::string>());
        a.erase("category");
        out << (annotation_id > 1 ? "," : "") << a.dump();
        ++annotation_id;
      }
      line["image"]["id"] = image_id;
      line["pose"]["image_id"] = image_id;
      images.push_back(std::move(line["image"]));
      poses.push_back(std::move(line["pose"]));
    }
    nlohmann::json cats = nlohmann::json::array();
    for (std::size_t i = 0; i < categories.size(); ++i) {
      cats.push_back({{"id", i + 1}, {"name", categories[i]}, {"supercategory", isPlantOrgan(categories[i]) ? "plant" : "fruit"}});
    }
    const nlohmann::json info = {{"description", "agri_fly synthetic dataset"}, {"version", "1"}};
    out << "],\"categories\":" << cats.dump() << ",\"images\":" << images.dump() << ",\"info\":" << info.dump()
        << ",\"licenses\":[]}";
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("dataset: cannot write " + tmp);
    }
  }
  renameOver(tmp, path);
  writeFileAtomically(dir + "/camera_poses.json", nlohmann::json({{"frames", poses}}).dump(1));
  return r;
}

struct DatasetWriter::Impl {
  std::string dir;
  CategoryResolver resolver;
  DatasetWriterParams params;
  int lines_fd = -1;  // annotations.jsonl, append-only
  std::size_t frames_written = 0, annotations_written = 0;

  // Background writer. The fields above are touched only by the thread writing frames (the
  // worker, or the caller when synchronous or after waitIdle under `mutex`).
  std::mutex mutex;
  std::condition_variable work_ready, space_or_idle;
  std::deque<Job> queue;
  bool busy = false;     // the worker is writing a job
  bool stopping = false;
  bool closed = false;
  std::string error;     // first failure not yet reported, + a count of later ones
  int later_errors = 0;
  std::thread worker;

  ~Impl() { closeLines(); }

  void recordError(const std::string& what) {
    if (error.empty()) {
      error = what;
    } else {
      ++later_errors;
    }
  }
  // Throws (and clears) the pending failure. Needs `mutex` held.
  void throwPendingError() {
    if (error.empty()) return;
    std::string what = error;
    if (later_errors > 0) what += " (and " + std::to_string(later_errors) + " later failures)";
    error.clear();
    later_errors = 0;
    throw std::runtime_error(what);
  }
  void waitIdle(std::unique_lock<std::mutex>& lock) {
    space_or_idle.wait(lock, [this] { return queue.empty() && !busy; });
  }
  void run() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      work_ready.wait(lock, [this] { return stopping || !queue.empty(); });
      if (queue.empty()) return;  // stopping, and every job written
      Job job = std::move(queue.front());
      queue.pop_front();
      busy = true;
      lock.unlock();
      std::string failure;
      try {
        write(job);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      lock.lock();
      if (!failure.empty()) recordError(failure);
      busy = false;
      space_or_idle.notify_all();
    }
  }

  void write(const Job& job);

  bool annotated(const std::string& category) const {
    const auto& a = params.annotate;
    return std::find(a.begin(), a.end(), category) != a.end() ||
           (!isPlantOrgan(category) && std::find(a.begin(), a.end(), "fruit") != a.end());
  }

  void openLines() {
    const std::string path = dir + "/" + kLines;
    lines_fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (lines_fd < 0) throw std::runtime_error("dataset: cannot open " + path + ": " + std::strerror(errno));
  }
  void closeLines() {
    if (lines_fd >= 0) ::close(lines_fd);
    lines_fd = -1;
  }
  // The repair may replace annotations.jsonl: reopen it afterwards unless closing.
  void merge(bool reopen) {
    closeLines();
    mergeDataset(dir, params.categories);
    if (reopen) openLines();
  }
};

DatasetWriter::DatasetWriter(std::string dir, CategoryResolver resolver, const DatasetWriterParams& params)
    : impl_(new Impl) {
  const std::string why = params.validate();
  if (!why.empty()) throw std::runtime_error("dataset: invalid DatasetWriterParams: " + why);
  if (!resolver) throw std::runtime_error("dataset: a category resolver is required");
  impl_->dir = dir;
  impl_->resolver = std::move(resolver);
  impl_->params = params;
  std::error_code ec;
  for (const char* sub : {"", "/images", "/depth", "/instance"}) {
    fs::create_directories(dir + sub, ec);
    if (ec || !fs::is_directory(dir + sub)) {
      throw std::runtime_error("dataset: cannot create directory " + dir + sub + ": " + ec.message());
    }
  }
  // An earlier writer may have been killed: make its dataset whole before adding to it.
  if (fs::exists(dir + "/" + kLines)) {
    impl_->merge(true);
  } else {
    impl_->openLines();
  }
  if (params.max_queued_frames > 0) impl_->worker = std::thread([this] { impl_->run(); });
}

DatasetWriter::~DatasetWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << e.what() << std::endl;  // reported: a destructor must not throw
  }
}

void DatasetWriter::close() {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lock(d.mutex);
  if (!d.closed) {
    d.waitIdle(lock);
    d.closed = true;
    d.stopping = true;
    d.work_ready.notify_all();
    if (d.worker.joinable()) {
      lock.unlock();
      d.worker.join();
      lock.lock();
    }
    try {
      d.merge(false);
    } catch (const std::exception& e) {
      d.recordError(e.what());
    }
  }
  d.throwPendingError();
}

std::size_t DatasetWriter::frameCount() const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->waitIdle(lock);
  return impl_->frames_written;
}

std::size_t DatasetWriter::annotationCount() const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->waitIdle(lock);
  return impl_->annotations_written;
}

void DatasetWriter::flush() {
  Impl& d = *impl_;
  std::unique_lock<std::mutex> lock(d.mutex);
  d.waitIdle(lock);
  d.throwPendingError();
  if (!d.closed) d.merge(true);
}

std::string DatasetWriter::addFrame(const std::string& camera_name, std::int64_t stamp_ns,
                                    const PinholeCameraParams& camera, const Eigen::Isometry3d& world_T_optical,
                                    RenderedFrame frame, std::unordered_map<PartId, double> visible_fraction) {
  const std::size_t n = static_cast<std::size_t>(frame.width_px) * frame.height_px;
  if (frame.rgb.size() != n * 3 || frame.instance.size() != n) {
    throw std::runtime_error("dataset: frame of camera '" + camera_name + "' needs rgb and instance images");
  }
  Impl& d = *impl_;
  Job job{camera_name, stamp_ns, camera, world_T_optical, std::move(frame), std::move(visible_fraction)};
  const std::string rgb_rel = "images/" + stemOf(camera_name, stamp_ns) + ".png";
  std::unique_lock<std::mutex> lock(d.mutex);
  if (d.closed) throw std::runtime_error("dataset: addFrame after close()");
  d.throwPendingError();
  if (d.params.max_queued_frames == 0) {
    d.write(job);  // synchronous: failures propagate from here
    return rgb_rel;
  }
  d.space_or_idle.wait(lock, [&d] { return d.queue.size() < static_cast<std::size_t>(d.params.max_queued_frames); });
  d.queue.push_back(std::move(job));
  d.work_ready.notify_one();
  return rgb_rel;
}

void DatasetWriter::Impl::write(const Job& job) {
  const RenderedFrame& frame = job.frame;
  const std::string& camera_name = job.camera_name;
  const std::int64_t stamp_ns = job.stamp_ns;
  const PinholeCameraParams& camera = job.camera;
  const Eigen::Isometry3d& world_T_optical = job.world_T_optical;
  const std::unordered_map<PartId, double>& visible_fraction = job.visible_fraction;
  const int w = frame.width_px, h = frame.height_px;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  Impl& d = *this;
  const std::string stem = stemOf(camera_name, stamp_ns);
  const std::string rgb_rel = "images/" + stem + ".png";

  // Images first: if any fails, the JSON never references a missing file.
  cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  writePngAtomically(d.dir + "/" + rgb_rel, bgr);
  const bool has_depth = d.params.write_depth && frame.depth_m.size() == n;
  if (has_depth) {
    cv::Mat depth_mm(h, w, CV_16UC1);
    for (std::size_t i = 0; i < n; ++i) {
      const float z = frame.depth_m[i];
      const double mm = std::isfinite(z) ? std::round(z * 1000.0) : 0.0;
      depth_mm.ptr<std::uint16_t>()[i] = static_cast<std::uint16_t>(std::min(mm, 65535.0));
    }
    writePngAtomically(d.dir + "/depth/" + stem + ".png", depth_mm);
  }
  if (d.params.write_instance) {
    cv::Mat ids(h, w, CV_8UC3);  // OpenCV stores BGR: B = id >> 16, G = id >> 8, R = id
    for (std::size_t i = 0; i < n; ++i) {
      const PartId id = frame.instance[i];
      std::uint8_t* px = ids.ptr<std::uint8_t>() + 3 * i;
      px[0] = static_cast<std::uint8_t>((id >> 16) & 0xFF);
      px[1] = static_cast<std::uint8_t>((id >> 8) & 0xFF);
      px[2] = static_cast<std::uint8_t>(id & 0xFF);
    }
    writePngAtomically(d.dir + "/instance/" + stem + ".png", ids);
  }

  // One column-major sweep builds every part's bbox, area and RLE at once.
  std::unordered_map<PartId, PartPixels> parts;
  std::unordered_map<PartId, std::string> category_of;
  PartId last_id = kNoPart;
  PartPixels* last = nullptr;
  for (int u = 0; u < w; ++u) {
    for (int v = 0; v < h; ++v) {
      const PartId id = frame.instance[frame.index(u, v)];
      if (id == kNoPart) continue;
      if (id != last_id) {  // parts come in runs down a column: look up once per run
        last_id = id;
        auto cat = category_of.find(id);
        if (cat == category_of.end()) {
          std::string name = d.resolver(id);
          if (!name.empty() && !d.annotated(name)) name.clear();
          cat = category_of.emplace(id, std::move(name)).first;
        }
        last = cat->second.empty() ? nullptr : &parts[id];  // unordered_map references survive rehashing
      }
      if (!last) continue;
      PartPixels& p = *last;
      const std::size_t i = static_cast<std::size_t>(u) * h + v;
      ++p.count;
      p.min_u = std::min(p.min_u, u);
      p.min_v = std::min(p.min_v, v);
      p.max_u = std::max(p.max_u, u);
      p.max_v = std::max(p.max_v, v);
      if (d.params.write_segmentation) {
        if (!p.rle.empty() && p.end == i) {
          ++p.rle.back();
        } else {
          p.rle.push_back(static_cast<std::uint32_t>(i - p.end));
          p.rle.push_back(1);
        }
      }
      p.end = i + 1;
    }
  }
  std::vector<PartId> ids;
  for (const auto& kv : parts) {
    if (kv.second.count >= d.params.min_visible_px) ids.push_back(kv.first);
  }
  std::sort(ids.begin(), ids.end());

  // One line per frame, ids assigned by mergeDataset: the line needs nothing of earlier frames.
  std::string line = "{\"annotations\":[";
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const PartId id = ids[k];
    PartPixels& p = parts[id];
    nlohmann::json a = {{"category", category_of[id]},
                        {"bbox", {p.min_u, p.min_v, p.max_u - p.min_u + 1, p.max_v - p.min_v + 1}},
                        {"area", p.count},
                        {"iscrowd", 0}};
    nlohmann::json attributes = {{"part_id", id}};
    auto vis = visible_fraction.find(id);
    if (vis != visible_fraction.end()) attributes["visibility"] = vis->second;
    a["attributes"] = attributes;
    if (d.params.write_segmentation) {
      p.rle.push_back(static_cast<std::uint32_t>(n - p.end));
      a["segmentation"] = {{"size", {h, w}}, {"counts", p.rle}};
    }
    if (k > 0) line += ',';
    line += a.dump();
  }

  const Eigen::Quaterniond q(world_T_optical.linear());
  const Eigen::Vector3d t = world_T_optical.translation();
  nlohmann::json pose = {{"position_m", {t.x(), t.y(), t.z()}}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
  nlohmann::json intrinsics = {{"fx", camera.fx_px}, {"fy", camera.fy_px}, {"cx", camera.cx_px}, {"cy", camera.cy_px}};
  // exposure_ev: the camera's exposure in stops (0: the lighting model's own scale; docs/renderer.md, "Exposure").
  nlohmann::json image = {{"file_name", rgb_rel}, {"width", w},           {"height", h},
                          {"camera", camera_name}, {"stamp_ns", stamp_ns}, {"exposure_ev", std::log2(frame.exposure)}};
  if (has_depth) image["depth_file"] = "depth/" + stem + ".png";
  if (d.params.write_instance) image["instance_file"] = "instance/" + stem + ".png";
  const nlohmann::json frame_pose = {{"file_name", rgb_rel},
                                     {"camera", camera_name},
                                     {"stamp_ns", stamp_ns},
                                     {"frame", "world_T_optical (optical: z forward, x right, y down)"},
                                     {"pose", pose},
                                     {"intrinsics", intrinsics}};
  line += "],\"image\":" + image.dump() + ",\"pose\":" + frame_pose.dump() + "}\n";
  appendLine(d.lines_fd, line, d.dir + "/" + kLines);
  ++d.frames_written;
  d.annotations_written += ids.size();
}

}  // namespace agri_fly
