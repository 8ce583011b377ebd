#include "control/runtime/rig_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "control/common/input_error.hpp"
#include "control/common/printable.hpp"
#include "control/common/write_error.hpp"

namespace forcebot::runtime {

const char* const kRigLogColumns[] = {
    "t_s",         "r_phase",      "r_fx_N",       "r_fz_N",       "r_x_m",        "r_z_m",
    "r_vx_mps",    "r_vz_mps",     "r_vx_cmd_mps", "r_vz_cmd_mps", "l_phase",      "l_fx_N",
    "l_fz_N",      "l_x_m",        "l_z_m",        "l_vx_mps",     "l_vz_mps",     "l_vx_cmd_mps",
    "l_vz_cmd_mps", "walk_speed_mps", "travel_x_m", "travel_z_m",   "fault",
    "stop"};
const std::size_t kRigLogNumColumns = sizeof(kRigLogColumns) / sizeof(kRigLogColumns[0]);

namespace {

// One CSV row (with its newline) into buf; returns its length. The one formatter of both writers.
int FormatRow(const RigLogRow& r, char* buf, std::size_t n) {
  const RigLogFoot& a = r.r;
  const RigLogFoot& b = r.l;
  return std::snprintf(buf, n,
                       "%.6f,%d,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,"
                       "%.6f,%.6f,%.6f,%d,%d\n",
                       r.t_s, a.phase, a.fx_N, a.fz_N, a.x_m, a.z_m, a.vx_mps, a.vz_mps, a.vx_cmd_mps, a.vz_cmd_mps,
                       b.phase, b.fx_N, b.fz_N, b.x_m, b.z_m, b.vx_mps, b.vz_mps, b.vx_cmd_mps, b.vz_cmd_mps,
                       r.walk_speed_mps, r.travel_x_m, r.travel_z_m, r.fault, r.stop);
}

std::string HeaderLine() {
  std::string h;
  for (std::size_t c = 0; c < kRigLogNumColumns; ++c) h += std::string(c ? "," : "") + kRigLogColumns[c];
  return h + "\n";
}

// Formats rows [from, to) into `text` (cleared first).
void FormatRows(const RigLogRow* rows, std::size_t from, std::size_t to, std::string& text) {
  text.clear();
  char line[1024];
  for (std::size_t i = from; i < to; ++i) {
    const int len = FormatRow(rows[i], line, sizeof line);
    text.append(line, static_cast<std::size_t>(std::min<int>(len, static_cast<int>(sizeof line) - 1)));
  }
}

// write(2) until done; false (errno set) on failure.
bool WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::size_t CheckedLogRows(double seconds, double period_s, const std::string& what) {
  if (!(period_s > 0) || !std::isfinite(period_s)) throw InputError(what + ": the control period must be > 0 s");
  if (!(seconds >= 0) || !std::isfinite(seconds)) throw InputError(what + ": the run length must be a number >= 0 s");
  const double rows = seconds / period_s + 1.5;
  if (rows > static_cast<double>(RigLog::kMaxRows)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  ": %.4g s at a %.4g s period is %.4g control cycles, over the run budget of %zu cycles (%.0f s at "
                  "this period): shorten the run",
                  seconds, period_s, rows, RigLog::kMaxRows, static_cast<double>(RigLog::kMaxRows) * period_s);
    throw InputError(what + buf);
  }
  return static_cast<std::size_t>(rows);
}

struct RigLog::Stream {
  std::string path;
  int fd = -1;
  std::thread writer;
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  std::size_t written = 0;   // rows on file
  int error = 0;             // errno of the first failed write (0: none)
};

RigLog::RigLog(std::size_t capacity_rows) {
  if (capacity_rows > kMaxRows)
    throw InputError("rig log: " + std::to_string(capacity_rows) + " rows asked, over the run budget of " +
                     std::to_string(kMaxRows) + " control cycles: shorten the run");
  rows_.reserve(capacity_rows);
}

RigLog::~RigLog() {
  try {
    FinishStream();
  } catch (...) {
    // reported by FinishStream's callers; a destructor must not throw
  }
}

std::vector<RigLogRow> RigLog::rows() const {
  const std::size_t n = count_.load(std::memory_order_acquire);
  return std::vector<RigLogRow>(rows_.data(), rows_.data() + n);
}

void RigLog::StreamTo(const std::string& path) {
  FinishStream();
  auto s = std::make_unique<Stream>();
  s->path = path;
  s->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s->fd < 0) throw WriteError(path, errno);
  if (!WriteAll(s->fd, HeaderLine())) {
    const int e = errno;
    ::close(s->fd);
    throw WriteError(path, e);
  }
  Stream* raw = s.get();
  const RigLogRow* base = rows_.data();
  s->writer = std::thread([this, raw, base] {
    std::string text;
    std::unique_lock<std::mutex> lock(raw->mutex);
    for (;;) {
      const bool stopping = raw->stop;
      lock.unlock();
      const std::size_t n = count_.load(std::memory_order_acquire);
      if (n > raw->written && raw->error == 0) {
        FormatRows(base, raw->written, n, text);
        if (WriteAll(raw->fd, text)) raw->written = n;
        else raw->error = errno ? errno : EIO;
      }
      lock.lock();
      if (stopping) break;
      raw->wake.wait_for(lock, std::chrono::duration<double>(kStreamPeriod_s), [raw] { return raw->stop; });
    }
  });
  stream_ = std::move(s);
}

void RigLog::FinishStream() {
  if (!stream_) return;
  {
    std::lock_guard<std::mutex> lock(stream_->mutex);
    stream_->stop = true;
  }
  stream_->wake.notify_all();
  if (stream_->writer.joinable()) stream_->writer.join();
  int error = stream_->error;
  if (::close(stream_->fd) != 0 && error == 0) error = errno;
  const std::string path = stream_->path;
  stream_.reset();
  if (error) throw WriteError(path, error);
}

void WriteRigLogCsv(const std::vector<RigLogRow>& rows, const std::string& path) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, errno);
  std::string text = HeaderLine();
  bool ok = WriteAll(fd, text);
  constexpr std::size_t kBlock = 4096;
  for (std::size_t i = 0; ok && i < rows.size(); i += kBlock) {
    FormatRows(rows.data(), i, std::min(rows.size(), i + kBlock), text);
    ok = WriteAll(fd, text);
  }
  int e = ok ? 0 : (errno ? errno : EIO);
  if (::close(fd) != 0 && e == 0) e = errno;
  if (e) {
    ::unlink(tmp.c_str());
    throw WriteError(path, e);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw WriteError(path, errno);
}

const std::vector<double>& RigLogTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  throw InputError(path + ": no column '" + name + "'");
}

bool RigLogTable::Has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

RigLogTable ReadRigLogCsv(const std::string& path, const RigLogReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the rig log");
  RigLogTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ":1: empty file, expected a CSV header");
  t.names = SplitCsv(line);
  std::vector<std::string> required = options.required;
  if (std::find(required.begin(), required.end(), "t_s") == required.end()) required.insert(required.begin(), "t_s");
  std::string missing;
  for (const auto& r : required)
    if (!t.Has(r)) missing += (missing.empty() ? "" : ", ") + r;
  if (!missing.empty()) throw InputError(path + ":1: missing column(s): " + missing);
  t.columns.assign(t.names.size(), {});
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    if (in.eof()) {  // no newline after it: the writer was cut off in this line
      t.torn_line = lineno;
      std::cerr << "forcebot: warning: " << path << ":" << lineno
                << ": torn last line (no newline: the run ended while writing it) dropped\n";
      break;
    }
    const auto cells = SplitCsv(line);
    if (cells.size() != t.names.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(t.names.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& s = cells[c];
      char* end = nullptr;
      errno = 0;
      double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
        throw InputError(path + ":" + std::to_string(lineno) + ": column " + Printable(t.names[c]) + ": '" + Printable(s) + "' is not a number");
      t.columns[c].push_back(v);
    }
  }
  t.rows = t.columns.empty() ? 0 : t.columns[0].size();
  if (t.rows < 2) throw InputError(path + ": fewer than 2 rows");
  const auto& time = t.Column("t_s");
  std::vector<double> dts(t.rows - 1);
  for (std::size_t i = 1; i < t.rows; ++i) {
    dts[i - 1] = time[i] - time[i - 1];
    if (!(dts[i - 1] > 0))
      throw InputError(path + ":" + std::to_string(i + 2) + ": column t_s: time does not increase (" +
                       std::to_string(time[i - 1]) + " -> " + std::to_string(time[i]) + ")");
  }
  std::vector<double> sorted = dts;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  t.dt_s = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dts.size(); ++i)
    if (std::abs(dts[i] - t.dt_s) > options.max_period_jitter * t.dt_s) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ":%zu: column t_s: non-uniform time: step %.6g s against the median %.6g s", i + 3,
                    dts[i], t.dt_s);
      throw InputError(path + buf);
    }
  for (const auto& r : required) {
    const auto& col = t.Column(r);
    std::size_t run = 0;
    for (std::size_t i = 0; i < col.size(); ++i) {
      run = std::isnan(col[i]) ? run + 1 : 0;
      if (run > options.max_nan_run)
        throw InputError(path + ":" + std::to_string(i + 2) + ": column " + r + ": a run of more than " +
                         std::to_string(options.max_nan_run) + " NaN values (rows " + std::to_string(i + 2 - run + 1) +
                         "-" + std::to_string(i + 2) + ")");
    }
  }
  return t;
}

}  // namespace forcebot::runtime
