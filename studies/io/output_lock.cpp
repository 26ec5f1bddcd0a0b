#include "studies/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "studies/io/input_error.hpp"

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

// Who holds the lock, from the line its holder wrote: "process PID (WHAT)", or a note when
// the file holds no id yet (the holder locks first and writes just after).
std::string LockHolder(int descriptor) {
  char buffer[256] = {};
  const ssize_t size = ::pread(descriptor, buffer, sizeof buffer - 1, 0);
  std::string line(buffer, size > 0 ? static_cast<std::size_t>(size) : 0);
  line = line.substr(0, line.find('\n'));
  const std::size_t digits = line.find_first_not_of("0123456789");
  const std::string pid = line.substr(0, digits);
  if (pid.empty() || pid.size() > 9) return "a process that has not written its id yet";
  std::string what = digits == std::string::npos ? "" : line.substr(digits + 1);
  for (char& c : what)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';  // the file is not trusted text
  return "process " + pid + (what.empty() ? "" : ", " + what);
}

// Why the locked file is not one that clutchopt wrote ("" when it is): a lock file is a
// regular file holding nothing, or the line "PID WHAT" its holder wrote.
std::string NotALockFile(int descriptor) {
  struct stat status {};
  if (::fstat(descriptor, &status) != 0) return std::string("cannot be read: ") + std::strerror(errno);
  if (!S_ISREG(status.st_mode)) return "is not a regular file";
  if (status.st_size == 0) return "";
  char buffer[16] = {};
  const ssize_t size = ::pread(descriptor, buffer, sizeof buffer, 0);
  std::size_t digits = 0;
  while (digits < 10 && static_cast<ssize_t>(digits) < size && buffer[digits] >= '0' && buffer[digits] <= '9') ++digits;
  if (status.st_size > 4096 || digits == 0 || digits > 9 || static_cast<ssize_t>(digits) >= size || buffer[digits] != ' ')
    return "holds something clutchopt did not write (a lock file holds the line \"PID COMMAND\")";
  return "";
}

bool SameFile(int descriptor, const fs::path& path) {
  struct stat held {};
  struct stat named {};
  return ::fstat(descriptor, &held) == 0 && ::lstat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
         held.st_ino == named.st_ino;
}

}  // namespace

std::optional<std::string> LockFileHolder(const fs::path& lock_file) {
  const int descriptor = ::open(lock_file.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (descriptor < 0) return std::nullopt;
  struct stat status {};
  std::optional<std::string> holder;
  if (::fstat(descriptor, &status) == 0 && S_ISREG(status.st_mode) && ::flock(descriptor, LOCK_EX | LOCK_NB) != 0 &&
      errno == EWOULDBLOCK)
    holder = LockHolder(descriptor);
  ::close(descriptor);  // releases the probe's lock, if it got it
  return holder;
}

fs::path OutputLockPath(const fs::path& target) { return target.parent_path() / ("." + target.filename().string() + ".lock"); }

OutputLock::OutputLock(const fs::path& target, const std::string& holder) : path_(OutputLockPath(target)) {
  const std::string what = "output folder '" + target.string() + "': ";
  const std::string file = "'" + path_.string() + "'";
  // A holder that ends removes the file while it still holds the lock; a run that opened the
  // old file just before then locks a file no longer at the path, sees so, and tries again.
  // Each retry means another run finished in between, so a few suffice.
  for (int attempt = 0; descriptor_ < 0; ++attempt) {
    const int descriptor = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (descriptor < 0) {
      const int error = errno;
      if (error == ELOOP)
        throw InputError(what + "its lock file " + file + " is a symbolic link; clutchopt does not follow it: remove it");
      throw InputError(what + "cannot create its lock file " + file + ": " + std::strerror(error) +
                       "; nothing was changed; allowed: a folder you may write to, without a folder of that name");
    }
    if (::flock(descriptor, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string other = error == EWOULDBLOCK ? LockHolder(descriptor) : "";
      ::close(descriptor);
      if (error == EWOULDBLOCK)
        throw InputError(what + "another clutchopt run (" + other + ") is writing it now and holds its lock " + file +
                         "; nothing was changed; allowed: one run per output folder at a time: wait for that run to "
                         "end or stop it, then run again (an interrupted run continues with --resume)");
      throw InputError(what + "cannot lock its lock file " + file + ": " + std::strerror(error));
    }
    if (SameFile(descriptor, path_)) {
      // Only a file clutchopt wrote is taken over (one a run that died left, or an empty one a
      // run left before writing its id): a user's own file or FIFO of that name is not
      // truncated and deleted.
      if (const std::string problem = NotALockFile(descriptor); !problem.empty()) {
        ::close(descriptor);
        throw InputError(what + "its lock file " + file + " " + problem +
                         "; nothing was changed; allowed: no file of that name, or one a clutchopt run left: move "
                         "that file away");
      }
      descriptor_ = descriptor;
    } else {
      ::close(descriptor);
      if (attempt >= 16) throw InputError(what + "its lock file " + file + " keeps being replaced by other runs; try again");
    }
  }
  emergency_release_ = std::make_unique<EmergencyLockRelease>(path_.string(), descriptor_);
  const std::string line = std::to_string(::getpid()) + " " + holder + "\n";
  // Best effort: the id only improves the message of a refused run.
  [[maybe_unused]] const bool written = ::ftruncate(descriptor_, 0) == 0 &&
                                        ::pwrite(descriptor_, line.data(), line.size(), 0) == static_cast<ssize_t>(line.size());
}

OutputLock::~OutputLock() {
  const CleanupScope cleanup;  // not cut short by a second stop signal
  emergency_release_.reset();
  // Removed while still locked, and only when it is still our file (see the constructor).
  if (SameFile(descriptor_, path_)) ::unlink(path_.c_str());
  ::close(descriptor_);
}

}  // namespace clutchopt
