#include "studies/engine/progress.hpp"

#include <unistd.h>

namespace clutchopt::engine {

Progress::Progress(std::string label, std::int64_t total, std::int64_t already, std::FILE* stream)
    : label_(std::move(label)),
      total_(total),
      already_(already),
      stream_(stream),
      terminal_(::isatty(::fileno(stream)) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::Update(std::int64_t done, std::int64_t failed) {
  const auto now = std::chrono::steady_clock::now();
  const double interval_s = terminal_ ? 0.1 : 5.0;
  if (std::chrono::duration<double>(now - last_print_).count() < interval_s) return;
  last_print_ = now;
  Print(done, failed, false);
}

void Progress::Finish(std::int64_t done, std::int64_t failed) { Print(done, failed, true); }

void Progress::Print(std::int64_t done, std::int64_t failed, bool last) {
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate_per_s = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const std::int64_t remaining = total_ - already_ - done;
  char eta[32] = "ETA ?";
  if (last)
    std::snprintf(eta, sizeof eta, "%.1f s elapsed", elapsed_s);
  else if (rate_per_s > 0.0)
    std::snprintf(eta, sizeof eta, "ETA %.0f s", static_cast<double>(remaining) / rate_per_s);
  std::fprintf(stream_, "%s  %s: %lld/%lld cases, %lld failed, %.4g cases/s, %s%s", terminal_ ? "\r" : "",
               label_.c_str(), static_cast<long long>(already_ + done), static_cast<long long>(total_),
               static_cast<long long>(failed), rate_per_s, eta, terminal_ && !last ? "   " : "\n");
  std::fflush(stream_);
}

}  // namespace clutchopt::engine
