#include "agri_fly/scene/scene_cache.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/content_digest.h"
#include "agri_fly/common/yaml_reader.h"
#include "agri_fly/plants/plant_factory.h"
#include "scene_code_digest.h"
#include "scene_impl.h"

namespace agri_fly {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "agri_fly scene\n";
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kEndMarker = 0x21444e45;  // "END!"
// A count larger than this is a corrupt file, not a scene (it would not fit in memory).
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 34;

/// Types written as their bytes: plain values, and Eigen's fixed-size vectors and matrices (which
/// hold only their coefficients but are not formally trivially copyable).
template <class T>
constexpr bool kPlainBytes = std::is_trivially_copyable_v<T> || std::is_base_of_v<Eigen::PlainObjectBase<T>, T>;

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <class T>
  void pod(const T& v) {
    static_assert(kPlainBytes<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void text(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  /// A vector of plain values (Eigen fixed-size vectors, Rgb8, ids): one block of bytes.
  template <class T, class A>
  void array(const std::vector<T, A>& v) {
    static_assert(kPlainBytes<T>);
    pod<std::uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void box(const Eigen::AlignedBox3f& b) {
    pod(b.min());
    pod(b.max());
  }

 private:
  std::ofstream& out_;
};

/// Reads what Writer wrote, from memory (the mapped file); any short read or absurd count throws
/// std::runtime_error.
class Reader {
 public:
  Reader(const char* data, std::size_t size) : at_(data), end_(data + size) {}
  template <class T>
  T pod() {
    static_assert(kPlainBytes<T>);
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  std::string text() {
    std::string s(count(), '\0');
    bytes(s.data(), s.size());
    return s;
  }
  template <class T, class A>
  void array(std::vector<T, A>* v) {
    const std::size_t n = count();
    if (n * sizeof(T) > static_cast<std::size_t>(end_ - at_)) throw std::runtime_error("truncated");
    v->resize(n);
    bytes(v->data(), n * sizeof(T));
  }
  Eigen::AlignedBox3f box() {
    const auto lo = pod<Eigen::Vector3f>();
    const auto hi = pod<Eigen::Vector3f>();
    return Eigen::AlignedBox3f(lo, hi);
  }
  std::size_t count() {
    const auto n = pod<std::uint64_t>();
    if (n > kMaxCount) throw std::runtime_error("corrupt (a count of " + std::to_string(n) + ")");
    return static_cast<std::size_t>(n);
  }
  void bytes(void* to, std::size_t n) {
    if (n > static_cast<std::size_t>(end_ - at_)) throw std::runtime_error("truncated");
    std::memcpy(to, at_, n);
    at_ += n;
  }

 private:
  const char* at_;
  const char* end_;
};

/// A file mapped read-only into memory (the page cache is shared by the processes reading it).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        data_ = static_cast<const char*>(p);
        size_ = static_cast<std::size_t>(st.st_size);
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  const char* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

void writePlant(Writer& w, const PlacedPlant& p) {
  w.pod(p.plant_id);
  w.text(p.species);
  w.pod(p.pose.matrix());
  w.pod(p.scale);
  w.pod(p.seed);
  w.box(p.world_bounds);
  w.pod(p.first_part_id);
  w.pod(p.part_count);
}

PlacedPlant readPlant(Reader& r) {
  PlacedPlant p;
  p.plant_id = r.pod<std::uint32_t>();
  p.species = r.text();
  p.pose.matrix() = r.pod<Eigen::Matrix4d>();
  p.scale = r.pod<double>();
  p.seed = r.pod<std::uint64_t>();
  p.world_bounds = r.box();
  p.first_part_id = r.pod<PartId>();
  p.part_count = r.pod<std::uint32_t>();
  return p;
}

void writePart(Writer& w, const Part& p) {
  w.pod(p.id);
  w.pod(p.plant_id);
  w.pod(p.type);
  w.pod(p.level);
  w.pod(p.parent_id);
  w.pod(p.position_m);
  w.pod(p.orientation.coeffs());
  w.pod(p.size_m);
}

Part readPart(Reader& r) {
  Part p;
  p.id = r.pod<PartId>();
  p.plant_id = r.pod<std::uint32_t>();
  p.type = r.pod<PartType>();
  if (static_cast<int>(p.type) >= kPartTypeCount) throw std::runtime_error("corrupt (a part type)");
  p.level = r.pod<std::uint8_t>();
  p.parent_id = r.pod<PartId>();
  p.position_m = r.pod<Eigen::Vector3f>();
  p.orientation.coeffs() = r.pod<Eigen::Vector4f>();
  p.size_m = r.pod<Eigen::Vector3f>();
  return p;
}

void writeMesh(Writer& w, const TriangleMesh& m) {
  w.array(m.vertices_m);
  w.array(m.normals);
  w.array(m.colors);
  w.array(m.triangles);
  w.array(m.triangle_part_ids);
}

TriangleMesh readMesh(Reader& r) {
  TriangleMesh m;
  r.array(&m.vertices_m);
  r.array(&m.normals);
  r.array(&m.colors);
  r.array(&m.triangles);
  r.array(&m.triangle_part_ids);
  // Sizes only: the entry was written by writeSceneFile for this key (magic, key and end marker
  // are checked), and a full validate() of every vertex would cost as much as the read.
  const std::size_t n = m.vertices_m.size();
  if (m.normals.size() != n || m.colors.size() != n || m.triangle_part_ids.size() != m.triangles.size())
    throw std::runtime_error("corrupt mesh (array sizes)");
  return m;
}

void writeCapsule(Writer& w, const Capsule& c) {
  w.pod(c.a_m);
  w.pod(c.b_m);
  w.pod(c.radius_m);
  w.pod(c.part_id);
}

Capsule readCapsule(Reader& r) {
  Capsule c;
  c.a_m = r.pod<Eigen::Vector3f>();
  c.b_m = r.pod<Eigen::Vector3f>();
  c.radius_m = r.pod<float>();
  c.part_id = r.pod<PartId>();
  return c;
}

/// An advisory lock (flock) on a file, released when destroyed.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {}
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  bool opened() const { return fd_ >= 0; }
  bool tryLock() { return ::flock(fd_, LOCK_EX | LOCK_NB) == 0; }

 private:
  int fd_;
};

/// Deletes the least recently used entries (by modification time) beyond max_entries.
void pruneCache(const fs::path& dir, std::size_t max_entries, const fs::path& keep) {
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".scene") entries.emplace_back(e.last_write_time(ec), e.path());
  if (entries.size() <= max_entries) return;
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = max_entries; i < entries.size(); ++i) {
    if (entries[i].second == keep) continue;
    fs::remove(entries[i].second, ec);
    fs::path lock = entries[i].second;
    fs::remove(lock.replace_extension(".lock"), ec);
  }
}

}  // namespace

/// Scene's private parts for the cache file (a friend of Scene).
class SceneCacheAccess {
 public:
  static void write(const Scene& scene, const std::string& key, const std::string& path);
  static std::optional<Scene> read(const std::string& path, const std::string& key, const SceneParams& params,
                                   std::string* why);
};

std::string defaultSceneCacheDir() {
  if (const char* dir = std::getenv("AGRI_FLY_SCENE_CACHE"); dir && *dir)
    return std::string(dir) == "off" ? std::string() : std::string(dir);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/agri_fly/scenes";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/agri_fly/scenes";
  return "";
}

std::string sceneCacheKey(const std::string& scene_file, const SceneParams& params, const std::string& models_dir) {
  ContentDigest d;
  d.add(kMagic).add(std::to_string(kFormatVersion)).add(sceneCodeDigest());
  d.add("scene");
  if (!d.addFile(scene_file)) throw ConfigError(scene_file, "", "cannot read the scene file");
  d.add(&params.seed, sizeof(params.seed));
  // Every species file: a plant's geometry depends on its own, and the set is small.
  std::vector<fs::path> species;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(models_dir) / "species", ec))
    if (e.is_regular_file(ec)) species.push_back(e.path());
  std::sort(species.begin(), species.end());
  for (const fs::path& p : species) {
    d.add(p.filename().string());
    d.addFile(p.string());
  }
  for (const ImportedMeshParams& m : params.imports) {
    d.add(m.file);
    if (!d.addFile(m.file)) throw ConfigError(m.file, "", "cannot read the imported mesh");
  }
  return d.hex();
}

void writeSceneFile(const Scene& scene, const std::string& key, const std::string& path) {
  SceneCacheAccess::write(scene, key, path);
}

std::optional<Scene> readSceneFile(const std::string& path, const std::string& key, const SceneParams& params,
                                   std::string* why) {
  return SceneCacheAccess::read(path, key, params, why);
}

void SceneCacheAccess::write(const Scene& scene, const std::string& key, const std::string& path) {
  const Scene::Impl& s = *scene.impl_;
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    Writer w(out);
    out.write(kMagic, sizeof(kMagic) - 1);
    w.pod(kFormatVersion);
    w.text(key);
    w.pod<std::uint64_t>(s.plants.size());
    for (const auto& p : s.plants) writePlant(w, p);
    w.pod<std::uint64_t>(s.fixtures.size());
    for (const auto& p : s.fixtures) writePlant(w, p);
    w.pod<std::uint64_t>(s.parts.size());
    for (const auto& p : s.parts) writePart(w, p);
    w.pod<std::uint64_t>(s.chunks.size());
    for (const SceneChunk& c : s.chunks) {
      w.pod(c.plant_id);
      w.pod(c.kind);
      w.box(c.bounds);
      w.array(c.lod_max_distance_m);
      w.pod<std::uint64_t>(c.lods.size());
      for (const TriangleMesh& m : c.lods) writeMesh(w, m);
    }
    w.pod<std::uint64_t>(s.capsules.size());
    for (const auto& c : s.capsules) writeCapsule(w, c);
    w.pod(s.ground_id);
    w.pod(s.ground_extent.min());
    w.pod(s.ground_extent.max());
    w.pod(kEndMarker);
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  }
}

std::optional<Scene> SceneCacheAccess::read(const std::string& path, const std::string& key,
                                             const SceneParams& params, std::string* why) {
  const auto fail = [&](const std::string& reason) -> std::optional<Scene> {
    if (why) *why = path + ": " + reason;
    return std::nullopt;
  };
  const MappedFile file(path);
  if (!file.data()) return fail("not in the cache");
  try {
    Reader r(file.data(), file.size());
    std::string magic(sizeof(kMagic) - 1, '\0');
    if (file.size() < magic.size()) return fail("not a scene cache file");
    r.bytes(magic.data(), magic.size());
    if (magic != kMagic) return fail("not a scene cache file");
    if (r.pod<std::uint32_t>() != kFormatVersion) return fail("another cache format version");
    if (r.text() != key) return fail("another scene's entry");
    auto s = std::make_unique<Scene::Impl>();
    s->params = params;
    s->plants.resize(r.count());
    for (auto& p : s->plants) p = readPlant(r);
    s->fixtures.resize(r.count());
    for (auto& p : s->fixtures) p = readPlant(r);
    s->parts.resize(r.count());
    for (auto& p : s->parts) p = readPart(r);
    s->chunks.resize(r.count());
    for (SceneChunk& c : s->chunks) {
      c.plant_id = r.pod<std::uint32_t>();
      c.kind = r.pod<PartType>();
      c.bounds = r.box();
      r.array(&c.lod_max_distance_m);
      c.lods.resize(r.count());
      for (TriangleMesh& m : c.lods) m = readMesh(r);
      if (c.lods.empty() || c.lods.size() != c.lod_max_distance_m.size()) return fail("corrupt (a chunk's LODs)");
    }
    s->capsules.resize(r.count());
    for (auto& c : s->capsules) c = readCapsule(r);
    s->ground_id = r.pod<PartId>();
    const auto lo = r.pod<Eigen::Vector2f>();
    const auto hi = r.pod<Eigen::Vector2f>();
    s->ground_extent = Eigen::AlignedBox2f(lo, hi);
    if (r.pod<std::uint32_t>() != kEndMarker) return fail("corrupt (no end marker)");
    for (std::size_t i = 0; i < s->parts.size(); ++i)
      if (s->parts[i].id != i + 1) return fail("corrupt (part ids)");
    s->index();
    return Scene(std::move(s));
  } catch (const std::exception& e) {  // Reader's short reads, bad_alloc of a corrupt count
    return fail(e.what());
  }
}

LoadedScene loadSceneShared(const std::string& name_or_path, const std::string& scenes_dir,
                            const std::string& models_dir, std::optional<std::uint64_t> seed_override,
                            const SceneCacheParams& cache, const SceneLoadEvents& events,
                            std::optional<int> build_threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const std::string path = resolveScenePath(name_or_path, scenes_dir);
  SceneParams params = loadSceneParams(YamlReader::fromFile(path));
  if (seed_override) params.seed = *seed_override;
  if (build_threads) params.build_threads = *build_threads;
  const auto build = [&]() { return Scene(params, PlantFactory(models_dir), events.building); };
  const auto warn = [&](const std::string& what) {
    if (events.warning) events.warning(what);
  };
  if (cache.dir.empty()) return LoadedScene{build(), false, path, "", elapsed()};

  const std::string key = sceneCacheKey(path, params, models_dir);
  const fs::path dir(cache.dir);
  const std::string entry = (dir / (key + ".scene")).string();
  std::error_code ec;
  // An entry appears whole (written aside, then renamed): readers need no lock, so the processes
  // of a launch read a cached scene at once, side by side.
  std::string why;
  const auto read_entry = [&]() -> std::optional<LoadedScene> {
    std::optional<Scene> cached = readSceneFile(entry, key, params, &why);
    if (!cached) return std::nullopt;
    fs::last_write_time(entry, fs::file_time_type::clock::now(), ec);  // most recently used
    return LoadedScene{std::move(*cached), true, path, entry, elapsed()};
  };
  if (std::optional<LoadedScene> loaded = read_entry()) return std::move(*loaded);
  fs::create_directories(dir, ec);
  FileLock lock((dir / (key + ".lock")).string());
  if (!lock.opened()) {
    warn("scene cache " + cache.dir + " is not writable (" + std::strerror(errno) + "): building the scene here");
    return LoadedScene{build(), false, path, "", elapsed()};
  }
  // Polled, not blocking: the wait is reported, and a process killed while building releases the
  // lock with its file descriptor, so the next one in line builds.
  double next_report_s = 5.0;
  while (!lock.tryLock()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (elapsed() >= next_report_s) {
      if (events.waiting) events.waiting(elapsed());
      next_report_s += 5.0;
    }
  }
  // Whoever held the lock before may have written it meanwhile.
  if (std::optional<LoadedScene> loaded = read_entry()) return std::move(*loaded);
  if (fs::exists(entry, ec)) warn("scene cache entry unusable, rebuilding it: " + why);
  Scene scene = build();
  try {
    writeSceneFile(scene, key, entry);
    pruneCache(dir, std::max<std::size_t>(1, cache.max_entries), entry);
  } catch (const std::exception& e) {
    warn(std::string("scene cache not written: ") + e.what());
  }
  return LoadedScene{std::move(scene), false, path, entry, elapsed()};
}

}  // namespace agri_fly
