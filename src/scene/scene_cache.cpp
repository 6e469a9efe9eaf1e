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
  /// The field functions below serve both Writer and Reader: `values` writes here, reads there.
  template <class... T>
  void values(const T&... v) {
    (pod(v), ...);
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
  template <int D>
  void box(const Eigen::AlignedBox<float, D>& b) {
    pod(b.min());
    pod(b.max());
  }
  /// A count, then each element through `each(writer, element)`.
  template <class T, class A, class F>
  void sequence(const std::vector<T, A>& v, F each) {
    pod<std::uint64_t>(v.size());
    for (const T& e : v) each(*this, e);
  }
  /// What a Reader checks of what it read; nothing to check when writing.
  void check(bool, const char*) {}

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
  template <class... T>
  void values(T&... v) {
    ((v = pod<T>()), ...);
  }
  std::string text() {
    std::string s(count(), '\0');
    bytes(s.data(), s.size());
    return s;
  }
  void text(std::string& s) { s = text(); }
  template <class T, class A>
  void array(std::vector<T, A>& v) {
    const std::size_t n = count();
    if (n * sizeof(T) > static_cast<std::size_t>(end_ - at_)) throw std::runtime_error("truncated");
    v.resize(n);
    bytes(v.data(), n * sizeof(T));
  }
  template <int D>
  void box(Eigen::AlignedBox<float, D>& b) {
    const auto lo = pod<Eigen::Matrix<float, D, 1>>();
    const auto hi = pod<Eigen::Matrix<float, D, 1>>();
    b = Eigen::AlignedBox<float, D>(lo, hi);
  }
  /// A count, then each element through `each(reader, element)`.
  template <class T, class A, class F>
  void sequence(std::vector<T, A>& v, F each) {
    v.resize(count());
    for (T& e : v) each(*this, e);
  }
  /// Throws std::runtime_error(what) unless `ok` (what was read is corrupt).
  void check(bool ok, const char* what) {
    if (!ok) throw std::runtime_error(what);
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

// Each entry's fields, in file order, for a Writer (const objects) or a Reader (objects to fill).

template <class IO, class Plant>
void plantFields(IO& io, Plant& p) {
  io.values(p.plant_id);
  io.text(p.species);
  io.values(p.pose.matrix(), p.scale, p.seed);
  io.box(p.world_bounds);
  io.values(p.first_part_id, p.part_count);
}

template <class IO, class P>
void partFields(IO& io, P& p) {
  io.values(p.id, p.plant_id, p.type);
  io.check(static_cast<int>(p.type) < kPartTypeCount, "corrupt (a part type)");
  io.values(p.level, p.parent_id, p.position_m, p.orientation.coeffs(), p.size_m);
}

template <class IO, class Mesh>
void meshFields(IO& io, Mesh& m) {
  io.array(m.vertices_m);
  io.array(m.normals);
  io.array(m.colors);
  io.array(m.triangles);
  io.array(m.triangle_part_ids);
  // Sizes only: the entry was written by writeSceneFile for this key (magic, key and end marker
  // are checked), and a full validate() of every vertex would cost as much as the read.
  const std::size_t n = m.vertices_m.size();
  io.check(m.normals.size() == n && m.colors.size() == n && m.triangle_part_ids.size() == m.triangles.size(),
           "corrupt mesh (array sizes)");
}

template <class IO, class Chunk>
void chunkFields(IO& io, Chunk& c) {
  io.values(c.plant_id, c.kind);
  io.box(c.bounds);
  io.array(c.lod_max_distance_m);
  io.sequence(c.lods, [](IO& io, auto& m) { meshFields(io, m); });
  io.check(!c.lods.empty() && c.lods.size() == c.lod_max_distance_m.size(), "corrupt (a chunk's LODs)");
}

template <class IO, class C>
void capsuleFields(IO& io, C& c) {
  io.values(c.a_m, c.b_m, c.radius_m, c.part_id);
}

/// Everything of a built scene between the header (magic, version, key) and the end marker.
template <class IO, class Impl>
void sceneFields(IO& io, Impl& s) {
  io.sequence(s.plants, [](IO& io, auto& p) { plantFields(io, p); });
  io.sequence(s.fixtures, [](IO& io, auto& p) { plantFields(io, p); });
  io.sequence(s.parts, [](IO& io, auto& p) { partFields(io, p); });
  io.sequence(s.chunks, [](IO& io, auto& c) { chunkFields(io, c); });
  io.sequence(s.capsules, [](IO& io, auto& c) { capsuleFields(io, c); });
  io.values(s.ground_id);
  io.box(s.ground_extent);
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
    sceneFields(w, s);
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
    sceneFields(r, *s);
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
