// Output transactions: how every forcebot command writes its --out folder (not real-time; once per command).
//
//   OutputDir out(flags.out, "size");      // 1. lock --out, make a fresh work folder
//   job.out_dir = out.Path();              // 2. the job writes there (as to any folder)
//   out.AddInput(trial_path);              //    inputs recorded with their sha256
//   out.Commit();                          // 3. manifest.json, fsync, swap into place atomically
//
// Lock: `<parent>/.<name>.lock`, an flock held for the whole run (released by the kernel even on SIGKILL). A second
// run into the same folder gets InputError (exit 2) naming the holder's pid and command.
// Batch mode (size, replay, fit, can decode, render): the job writes into `<parent>/.<name>.work-<pid>/`; Commit
// writes manifest.json, fsyncs every file, then exchanges the work folder with the final one in one
// renameat2(RENAME_EXCHANGE) (a plain rename when there was none) and removes the earlier run's folder, so the
// final folder holds exactly this run's files, all complete. Without Commit (an exception, exit 2/1) the work
// folder is removed and the final folder is untouched. A work folder left by a killed run is removed by the next
// run that takes the lock.
// Live mode (rig): the run writes straight into the final folder (its log must be readable after a SIGKILL).
// The earlier run's files are removed at the start and manifest.json says "status": "running" (with the pid)
// until Commit rewrites it as "complete"; a run that ends by an exception leaves "incomplete".
// manifest.json: format, forcebot version and `git describe` (baked in at build time), the command line, the
// working directory, start and end times (UTC), the inputs (path, bytes, sha256) and every file written (path
// relative to the folder, bytes, sha256).
#pragma once

#include <string>
#include <vector>

namespace forcebot::output {

// The program's version, e.g. "0.1.0", and `git describe --always --dirty` of the source tree at build time.
const char* Version();
const char* GitDescribe();
// "forcebot 0.1.0 (git v0.1-12-gabcdef0)": what --version prints.
std::string VersionLine();

// The command line of this process, as recorded in every manifest (main() calls SetCommandLine first).
void SetCommandLine(int argc, const char* const* argv);
void SetCommandLine(std::vector<std::string> args);
const std::vector<std::string>& CommandLine();

// Hex SHA-256 of a file's contents (OpenSSL); throws InputError naming the file if it cannot be read.
std::string Sha256OfFile(const std::string& path);

class OutputDir {
 public:
  enum class Mode { kBatch, kLive };
  // Takes the lock on `final_dir` and prepares Path(). Throws InputError if the folder is locked by another
  // run or cannot be created.
  OutputDir(std::string final_dir, Mode mode = Mode::kBatch);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Where the job writes (the work folder in batch mode, the final folder in live mode).
  const std::string& Path() const { return path_; }
  const std::string& FinalPath() const { return final_; }
  // A path under Path() as it will be named after Commit (for messages: "wrote out/sizing/sizing.json").
  std::string Final(const std::string& path_under_work) const;

  // Records an input: a file, or a folder (each regular file under it). Missing paths are skipped.
  void AddInput(const std::string& path);
  // Batch mode: copies `name` from the final folder's earlier run into the work folder, for jobs that merge
  // with what they wrote before (fit.json). Nothing if there is no such file.
  void CarryOver(const std::string& name);

  // Writes manifest.json and puts the folder in place. Returns the final paths of the files written (manifest
  // included), sorted. Throws WriteError (exit 1) naming the file if a write, fsync or rename fails; the final
  // folder is then untouched (batch) or keeps "incomplete" (live).
  std::vector<std::string> Commit();

 private:
  void Lock();
  void WriteManifest(const std::string& status, bool list_files);

  std::string final_, parent_, name_, path_, lock_path_, started_utc_;
  Mode mode_;
  int lock_fd_ = -1;
  bool committed_ = false;
  struct Input {
    std::string path, sha256;
    unsigned long long bytes;
  };
  std::vector<Input> inputs_;
};

}  // namespace forcebot::output
