// The rig log: one row per control cycle, written by the runtime (simulated or real rig), read by the
// fitting and the reports. CSV with exactly the columns of kRigLogColumns, plus a JSON sidecar
// (log.json: the profile, versions, the user model, the run's settings).
// Appending a row is real-time safe (preallocated, no allocation, drops and counts when full);
// writing and reading files is not (slow path, after or outside the loop).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace forcebot::runtime {

// The columns, in order. Phase 1 = stance, 0 = swing; forces as measured by the sensor, on the
// platform, rig axes; fault 0 = none (control::FaultCode).
extern const char* const kRigLogColumns[];
extern const std::size_t kRigLogNumColumns;

struct RigLogFoot {
  int phase = 1;
  double fx_N = 0, fz_N = 0;
  double x_m = 0, z_m = 0;
  double vx_mps = 0, vz_mps = 0;
  double vx_cmd_mps = 0, vz_cmd_mps = 0;
};

struct RigLogRow {
  double t_s = 0;
  RigLogFoot r, l;
  double walk_speed_mps = 0;
  double travel_x_m = 0, travel_z_m = 0;
  int fault = 0;  // the supervisor's first latched FaultCode (0: none)
  int stop = 0;   // why the rig is stopping or held: the StopCause (0: not stopping)
};

// A preallocated log: Append never allocates; rows past the capacity are counted as dropped.
// Streaming (StreamTo, for the real-time `rig` runs): a writer thread appends the new rows to the CSV file in blocks
// every kStreamPeriod_s (20 ms), so a run that is killed (SIGKILL, power aside) leaves a log that ends at most
// about 20 ms plus one block's formatting before the kill (well inside 100 ms); readers drop a torn last line.
// The 1 kHz side stays allocation- and syscall-free: Append stores the row in the preallocated array and publishes
// the count (release); the writer thread reads the rows below the count (acquire), formats and write(2)s them.
// The capacity is bounded (kMaxRows): a longer run is refused before anything is allocated.
class RigLog {
 public:
  static constexpr std::size_t kMaxRows = 4000000;    // 4000 s at 1 kHz (about 0.7 GB of rows)
  static constexpr double kStreamPeriod_s = 0.02;
  // Throws forcebot::InputError naming the bound if capacity_rows > kMaxRows.
  explicit RigLog(std::size_t capacity_rows);
  ~RigLog();
  RigLog(const RigLog&) = delete;
  RigLog& operator=(const RigLog&) = delete;

  void Append(const RigLogRow& row) noexcept {
    const std::size_t n = count_.load(std::memory_order_relaxed);
    if (n < rows_.capacity()) {
      rows_.push_back(row);  // within capacity: no allocation
      count_.store(n + 1, std::memory_order_release);
    } else {
      ++dropped_;
    }
  }
  // A copy of the rows appended so far (slow path).
  std::vector<RigLogRow> rows() const;
  std::uint64_t dropped() const { return dropped_; }

  // Starts streaming to `path` (the header now, the rows as they come). Throws WriteError naming the file.
  void StreamTo(const std::string& path);
  // Writes what is left, stops the writer thread and closes the file; throws WriteError if a write failed.
  // The destructor does the same but swallows the error.
  void FinishStream();

 private:
  struct Stream;
  std::vector<RigLogRow> rows_;
  std::atomic<std::size_t> count_{0};
  std::uint64_t dropped_ = 0;
  std::unique_ptr<Stream> stream_;
};

// Runs of `seconds` at `period_s`: the row count, checked against RigLog::kMaxRows before any cast or
// allocation. Throws forcebot::InputError naming `what` (e.g. "--duration 1e+05 s"), the count and the bound.
std::size_t CheckedLogRows(double seconds, double period_s, const std::string& what);

// Writes the CSV (header + rows) to a temporary name beside `path` and renames it into place, so `path` is always
// a whole log (an earlier or this one). Throws forcebot::WriteError naming the path and errno if it cannot.
void WriteRigLogCsv(const std::vector<RigLogRow>& rows, const std::string& path);

// A rig log as read back: every column by name (the kRigLogColumns ones at least), one value per row.
struct RigLogTable {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // [column][row]
  std::size_t rows = 0;
  double dt_s = 0;                            // median sample period
  int torn_line = 0;                          // the torn last line that was dropped (1-based), 0 if none
  // The column `name`; throws forcebot::InputError naming the file and the column if absent.
  const std::vector<double>& Column(const std::string& name) const;
  bool Has(const std::string& name) const;
};

struct RigLogReadOptions {
  std::vector<std::string> required;          // columns that must be there (default: none beyond t_s)
  double max_period_jitter = 0.05;            // |dt - median dt| / median dt beyond this -> non-uniform time
  std::size_t max_nan_run = 5;                // more consecutive NaNs than this in a required column -> error
};

// Reads a rig log CSV. A last line without its newline is torn (the run was cut off while writing it): dropped,
// with a warning on stderr and its number in torn_line.
// Throws forcebot::InputError naming file, line and column for: a missing file,
// a missing required column, a cell that is not a number, a row with the wrong number of cells,
// non-increasing or non-uniform time, a NaN run in a required column.
RigLogTable ReadRigLogCsv(const std::string& path, const RigLogReadOptions& options = {});

}  // namespace forcebot::runtime
