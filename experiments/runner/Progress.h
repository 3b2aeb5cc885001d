// Progress of a run: an in-place bar on a terminal, one plain line per trial otherwise.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <ostream>

namespace btit::runner {

/// Shows trials done / total, elapsed time and the estimated time remaining.
class ProgressDisplay {
 public:
  /// total trials of this run, done of them already finished before it; bar: redraw in place.
  ProgressDisplay(std::ostream& out, long total, long done, bool bar);
  /// Counts a finished trial (its record) and shows it.
  void trialFinished(const nlohmann::json& record);
  /// Refreshes the bar's clock (no-op for plain lines); cheap, call it often.
  void tick();
  /// Ends the bar's line and prints a summary.
  void finish();

 private:
  void drawBar();
  double elapsed() const;

  std::ostream& out_;
  long total_;
  long done_;
  long startDone_;
  bool bar_;
  long solved_ = 0;
  long unsolved_ = 0;
  long crashed_ = 0;
  long overran_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point lastDraw_;
};

/// "m:ss" or "h:mm:ss".
std::string formatDuration(double seconds);

}  // namespace btit::runner
