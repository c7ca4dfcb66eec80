#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace loopdyn::cli {

Progress::Progress(std::string command, bool quiet)
    : command_(std::move(command)),
      shown_(!quiet && ::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      painted_(start_) {
  if (!shown_) return;
  ticker_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::milliseconds(500));
      if (!stop_ && !finished_ && !stage_.empty() &&
          std::chrono::steady_clock::now() - painted_ >= std::chrono::milliseconds(400))
        paint_locked();
    }
  });
}

Progress::~Progress() {
  done();
  if (ticker_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    ticker_.join();
  }
}

void Progress::update(const std::string& stage, double fraction) {
  if (!shown_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  const bool news = stage != stage_;
  stage_ = stage;
  fraction_ = fraction;
  if (news || width_ == 0 || std::chrono::steady_clock::now() - painted_ >= std::chrono::milliseconds(100))
    paint_locked();
}

void Progress::paint_locked() {
  const auto now = std::chrono::steady_clock::now();
  painted_ = now;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  std::string line = fmt::format("{}: {}", command_, stage_);
  if (fraction_ >= 0) line += fmt::format(" {:3.0f} %", 100 * std::min(fraction_, 1.0));
  line += fmt::format(" ({:.0f} s)", std::floor(seconds));
  const size_t shown = line.size();
  if (line.size() < width_) line += std::string(width_ - line.size(), ' ');  // over the longer last line
  width_ = shown;
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
}

void Progress::done() {
  if (!shown_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (width_ > 0) {
    std::fprintf(stderr, "\r%s\r", std::string(width_, ' ').c_str());
    std::fflush(stderr);
  }
}

}  // namespace loopdyn::cli
