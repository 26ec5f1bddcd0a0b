// Progress of a many-case section on stderr: done/total, failed, cases/s, ETA. On a terminal
// one line rewritten in place (\r) at most 10 times a second; otherwise (a log file, CI) a
// plain line at most every 5 s, and always a last line.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace clutchopt::engine {

class Progress {
 public:
  /// `total`: cases of the section; `already`: recorded before this run (resumed).
  Progress(std::string label, std::int64_t total, std::int64_t already, std::FILE* stream = stderr);
  /// Reports `done` cases finished in this run (of total - already), `failed` of all recorded.
  void Update(std::int64_t done, std::int64_t failed);
  /// The last line (and a newline on a terminal).
  void Finish(std::int64_t done, std::int64_t failed);

 private:
  void Print(std::int64_t done, std::int64_t failed, bool last);

  std::string label_;
  std::int64_t total_;
  std::int64_t already_;
  std::FILE* stream_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace clutchopt::engine
