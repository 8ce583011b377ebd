// Output transactions (see output_dir.hpp): lock, work folder, manifest, atomic swap.
#include "tools/output/output_dir.hpp"

#include <fcntl.h>
#include <openssl/evp.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"

namespace forcebot::output {

namespace fs = std::filesystem;

namespace {

std::vector<std::string>& CommandLineStorage() {
  static std::vector<std::string> args;
  return args;
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// fsync a file or folder by path; throws WriteError naming it.
void SyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw WriteError(path, errno);
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw WriteError(path, e);
  }
  ::close(fd);
}

// A folder that a run may replace: absent, empty, or an earlier forcebot output (it has manifest.json).
bool MayReplace(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  return fs::is_empty(dir, ec) || fs::exists(fs::path(dir) / "manifest.json", ec);
}

struct FileEntry {
  std::string rel;
  unsigned long long bytes;
  std::string sha256;
};

std::vector<FileEntry> ListFiles(const std::string& root) {
  std::vector<FileEntry> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), root).generic_string();
    if (rel == "manifest.json" || rel == "manifest.json.tmp") continue;
    files.push_back({rel, static_cast<unsigned long long>(e.file_size()), Sha256OfFile(e.path().string())});
  }
  std::sort(files.begin(), files.end(), [](const FileEntry& a, const FileEntry& b) { return a.rel < b.rel; });
  return files;
}

}  // namespace

std::string VersionLine() { return std::string("forcebot ") + Version() + " (git " + GitDescribe() + ")"; }

void SetCommandLine(int argc, const char* const* argv) {
  CommandLineStorage().assign(argv, argv + argc);
}
void SetCommandLine(std::vector<std::string> args) { CommandLineStorage() = std::move(args); }
const std::vector<std::string>& CommandLine() { return CommandLineStorage(); }

std::string Sha256OfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read (for its sha256): " + std::strerror(errno));
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("sha256: OpenSSL init failed");
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.gcount() > 0) EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path + ": read error (for its sha256)");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &n);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

OutputDir::OutputDir(std::string final_dir, Mode mode) : mode_(mode) {
  fs::path p = fs::path(final_dir).lexically_normal();
  if (p.has_filename() == false && p.has_parent_path()) p = p.parent_path();  // "out/sizing/" -> "out/sizing"
  const std::string name = p.filename().string();
  if (final_dir.empty() || name.empty() || name == "." || name == "..")
    throw InputError("--out '" + final_dir + "': must name a folder of its own (e.g. out/sizing), not . or .. or /");
  final_ = p.string();
  name_ = name;
  parent_ = p.has_parent_path() ? p.parent_path().string() : ".";
  started_utc_ = UtcNow();
  std::error_code ec;
  fs::create_directories(parent_, ec);
  if (ec) throw InputError("--out " + final_ + ": cannot create " + parent_ + ": " + ec.message());
  Lock();
  if (!MayReplace(final_))
    throw InputError("--out " + final_ + ": exists and is not a forcebot output folder (no manifest.json), so its "
                     "files would be replaced: choose a new or empty folder");
  // Left by a run that was killed (we hold the lock, so nobody else is using them).
  for (const auto& e : fs::directory_iterator(parent_)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("." + name_ + ".work-", 0) == 0 || n.rfind("." + name_ + ".old-", 0) == 0) fs::remove_all(e.path(), ec);
  }
  const std::string pid = std::to_string(::getpid());
  if (mode_ == Mode::kBatch) {
    path_ = (fs::path(parent_) / ("." + name_ + ".work-" + pid)).string();
    if (!fs::create_directory(path_, ec) || ec)
      throw InputError("--out " + final_ + ": cannot create the work folder " + path_ + ": " + ec.message());
  } else {
    if (fs::exists(final_, ec)) {
      const std::string old = (fs::path(parent_) / ("." + name_ + ".old-" + pid)).string();
      fs::rename(final_, old, ec);
      if (ec) throw InputError("--out " + final_ + ": cannot move the earlier run aside: " + ec.message());
      fs::remove_all(old, ec);
    }
    if (!fs::create_directory(final_, ec) || ec)
      throw InputError("--out " + final_ + ": cannot create the folder: " + ec.message());
    path_ = final_;
    WriteManifest("running", false);
  }
}

void OutputDir::Lock() {
  lock_path_ = (fs::path(parent_) / ("." + name_ + ".lock")).string();
  lock_fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw InputError("--out " + final_ + ": cannot open the lock " + lock_path_ + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[256] = {};
    const ssize_t n = ::pread(lock_fd_, buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw InputError("--out " + final_ + ": in use by another forcebot run (" +
                     (holder.empty() ? std::string("pid unknown") : holder) + "; lock " + lock_path_ +
                     "): wait for it to finish or choose another --out");
  }
  std::string cmd;
  for (const auto& a : CommandLine()) cmd += (cmd.empty() ? "" : " ") + a;
  const std::string me = "pid " + std::to_string(::getpid()) + (cmd.empty() ? "" : ": " + cmd) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    throw WriteError(lock_path_, errno);
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_) {
    if (mode_ == Mode::kBatch) {
      if (!path_.empty()) fs::remove_all(path_, ec);
    } else if (!path_.empty()) {
      try {
        WriteManifest("incomplete", true);
      } catch (...) {
        // best effort: the run is failing already
      }
    }
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

std::string OutputDir::Final(const std::string& p) const {
  if (mode_ == Mode::kLive || p.rfind(path_, 0) != 0) return p;
  return final_ + p.substr(path_.size());
}

void OutputDir::AddInput(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) return;
  const auto add = [this](const std::string& f) {
    for (const auto& in : inputs_)
      if (in.path == f) return;
    std::error_code e2;
    inputs_.push_back({f, Sha256OfFile(f), static_cast<unsigned long long>(fs::file_size(f, e2))});
  };
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(path, ec))
      if (e.is_regular_file()) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) add(f);
  } else {
    add(path);
  }
}

void OutputDir::CarryOver(const std::string& name) {
  if (mode_ != Mode::kBatch) return;
  std::error_code ec;
  const fs::path from = fs::path(final_) / name;
  if (!fs::is_regular_file(from, ec)) return;
  fs::copy_file(from, fs::path(path_) / name, fs::copy_options::overwrite_existing, ec);
  if (ec) throw WriteError((fs::path(path_) / name).string(), ec.value());
}

void OutputDir::WriteManifest(const std::string& status, bool list_files) {
  nlohmann::json j;
  j["format"] = "forcebot output manifest 1";
  j["forcebot"] = {{"version", Version()}, {"git_describe", GitDescribe()}};
  j["command_line"] = CommandLine();
  std::error_code ec;
  j["working_directory"] = fs::current_path(ec).string();
  j["pid"] = ::getpid();
  j["status"] = status;
  j["started_utc"] = started_utc_;
  if (status != "running") j["finished_utc"] = UtcNow();
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : inputs_) inputs.push_back({{"path", in.path}, {"bytes", in.bytes}, {"sha256", in.sha256}});
  j["inputs"] = inputs;
  nlohmann::json files = nlohmann::json::array();
  if (list_files)
    for (const auto& f : ListFiles(path_)) files.push_back({{"path", f.rel}, {"bytes", f.bytes}, {"sha256", f.sha256}});
  j["files"] = files;
  const std::string tmp = (fs::path(path_) / "manifest.json.tmp").string();
  const std::string dst = (fs::path(path_) / "manifest.json").string();
  WriteFileChecked(tmp, j.dump(2) + "\n", true);
  if (std::rename(tmp.c_str(), dst.c_str()) != 0) throw WriteError(dst, errno);
}

std::vector<std::string> OutputDir::Commit() {
  WriteManifest("complete", true);
  std::vector<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(path_)) {
    if (!e.is_regular_file()) continue;
    if (mode_ == Mode::kBatch) SyncPath(e.path().string(), false);
    written.push_back(Final(e.path().string()));
  }
  std::sort(written.begin(), written.end());
  if (mode_ == Mode::kBatch) {
    SyncPath(path_, true);
    std::error_code ec;
    if (fs::exists(final_, ec)) {
      if (!MayReplace(final_))
        throw InputError("--out " + final_ + ": became a folder that is not a forcebot output while this run worked");
      // One atomic step: the final name now holds this run, the work name the earlier run.
      if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
        if (errno != EINVAL && errno != ENOSYS) throw WriteError(final_, errno);
        // A filesystem without RENAME_EXCHANGE: two renames (the final name is missing for a moment).
        const std::string old = (fs::path(parent_) / ("." + name_ + ".old-" + std::to_string(::getpid()))).string();
        if (std::rename(final_.c_str(), old.c_str()) != 0) throw WriteError(final_, errno);
        if (std::rename(path_.c_str(), final_.c_str()) != 0) throw WriteError(final_, errno);
        fs::remove_all(old, ec);
      }
      fs::remove_all(path_, ec);  // the earlier run
    } else if (std::rename(path_.c_str(), final_.c_str()) != 0) {
      throw WriteError(final_, errno);
    }
    SyncPath(parent_, true);
  }
  committed_ = true;
  return written;
}

}  // namespace forcebot::output
