#include "experiments/runner/Progress.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace btit::runner {

std::string formatDuration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char text[32];
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60,
                  total % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  }
  return text;
}

ProgressDisplay::ProgressDisplay(std::ostream& out, long total, long done, bool bar)
    : out_(out),
      total_(total),
      done_(done),
      startDone_(done),
      bar_(bar),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {
  if (bar_) {
    drawBar();
  }
}

double ProgressDisplay::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressDisplay::drawBar() {
  constexpr int kWidth = 30;
  const double fraction = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string line = "\r[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " +
                     std::to_string(done_) + "/" + std::to_string(total_) + " trials  elapsed " +
                     formatDuration(elapsed());
  const long ranHere = done_ - startDone_;
  // The rate of this session only: trials finished by an earlier run took no time here.
  if (ranHere > 0) {
    line += "  remaining ~" + formatDuration(elapsed() / ranHere * (total_ - done_));
  }
  if (crashed_ + overran_ > 0) {
    line +=
        "  (" + std::to_string(crashed_) + " crashed, " + std::to_string(overran_) + " overran)";
  }
  out_ << line << "\033[K" << std::flush;
  lastDraw_ = std::chrono::steady_clock::now();
}

void ProgressDisplay::trialFinished(const nlohmann::json& record) {
  ++done_;
  const std::string status = record.value("status", "");
  if (status == "solved") {
    ++solved_;
  }
  if (status == "unsolved") {
    ++unsolved_;
  }
  if (status == "crashed") {
    ++crashed_;
  }
  if (status == "overran") {
    ++overran_;
  }
  if (bar_) {
    drawBar();
    return;
  }
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.2f", record.value("wall_time", 0.0));
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string line = "[";
  line += std::to_string(done_);
  line += "/";
  line += std::to_string(total_);
  line += "] ";
  line += record.value("label", "");
  line += " trial ";
  line += std::to_string(record.value("trial", 0L));
  line += ": ";
  line += status;
  const nlohmann::json first = record.value("first_solution", nlohmann::json());
  if (first.is_object()) {
    const auto numberOr = [](const nlohmann::json& value) {
      return value.is_number() ? value.get<double>() : NAN;
    };
    char text[96];
    std::snprintf(text, sizeof text, ", first solution %.4g at %.3f s, final %.4g",
                  numberOr(first.value("cost", nlohmann::json())), first.value("time", 0.0),
                  numberOr(record.value("final_cost", nlohmann::json())));
    line += text;
  }
  out_ << line << " (" << wall << " s wall, elapsed " << formatDuration(elapsed()) << ")\n"
       << std::flush;
}

void ProgressDisplay::tick() {
  if (bar_ && std::chrono::steady_clock::now() - lastDraw_ > std::chrono::milliseconds(500)) {
    drawBar();
  }
}

void ProgressDisplay::finish() {
  if (bar_) {
    drawBar();
    out_ << "\n";
  }
  out_ << "ran " << (done_ - startDone_) << " trials in " << formatDuration(elapsed()) << ": "
       << solved_ << " solved, " << unsolved_ << " unsolved, " << crashed_ << " crashed, "
       << overran_ << " overran; " << done_ << "/" << total_ << " done\n"
       << std::flush;
}

}  // namespace btit::runner
