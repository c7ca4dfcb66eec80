#pragma once
// Progress of a long command on a terminal: one line on stderr, rewritten in place (\r) and
// cleared when the work is done. Nothing at all when stderr is not a terminal (a pipe, a file, the
// tests) or with --quiet, so that logs and scripts see only the command's own output.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace loopdyn::cli {

class Progress {
 public:
  /// `command` starts the line ("excite: ..."); shown when !quiet and stderr is a terminal.
  Progress(std::string command, bool quiet);
  ~Progress();  ///< clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool shown() const { return shown_; }
  /// What is being done now; `fraction` in [0, 1] of the whole, or negative when unknown (then the
  /// elapsed time only). Painted at once, then at most every 0.1 s; a ticker repaints the elapsed
  /// time while the work gives no news.
  void update(const std::string& stage, double fraction = -1);
  /// Clears the line (before the command prints its results or warnings).
  void done();

 private:
  void paint_locked();
  std::string command_;
  bool shown_ = false, finished_ = false, stop_ = false;
  std::string stage_;
  double fraction_ = -1;
  size_t width_ = 0;  ///< characters of the last line painted
  std::chrono::steady_clock::time_point start_, painted_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread ticker_;
};

}  // namespace loopdyn::cli
