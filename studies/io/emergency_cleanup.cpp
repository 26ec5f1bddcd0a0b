#include "studies/io/emergency_cleanup.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "studies/io/status_lines.hpp"

namespace clutchopt {
namespace {

// Room for a path within the CLI's own limits (a target path at most 3566 bytes, its staging
// and case-database names beside it) and for a message naming two of them.
constexpr std::size_t kPathBytes = 4096;
constexpr std::size_t kMessageBytes = 2 * kPathBytes + 512;
constexpr int kFolderSlots = 16, kLockSlots = 16, kGroupSlots = 64;
// How deep the handler descends into a staging folder (the deepest a run writes is 3 levels).
constexpr int kMaxDepth = 24;

// A slot's state: free, being written by its owner, armed (the handler may use it), taken by
// the handler (which then ends the process).
enum SlotState : int { kFree = 0, kFilling = 1, kArmed = 2, kTaken = 3 };

struct FolderSlot {
  std::atomic<int> state{kFree};
  unsigned long long sequence = 0;  ///< registration order: the newest one's message is printed
  char folder[kPathBytes];
  char cases[kPathBytes];
  char message[kMessageBytes];
  char message_with_cases[kMessageBytes];
  char parents[4 * kPathBytes];  ///< created parent folders, deepest first, each ended by '\0', then one more '\0'
};
struct LockSlot {
  std::atomic<int> state{kFree};
  int descriptor = -1;
  char file[kPathBytes];
};

FolderSlot folder_slots[kFolderSlots];
LockSlot lock_slots[kLockSlots];
std::atomic<pid_t> group_slots[kGroupSlots];
std::atomic<unsigned long long> next_sequence{1};
std::atomic<int> cleanup_scopes{0};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "used in a signal handler");

bool CopyText(char* to, std::size_t size, const std::string& from) {
  if (from.size() + 1 > size || from.find('\0') != std::string::npos) return false;
  std::memcpy(to, from.c_str(), from.size() + 1);
  return true;
}

template <class Slot, std::size_t N>
int Claim(Slot (&slots)[N]) {
  for (std::size_t k = 0; k < N; ++k) {
    int expected = kFree;
    if (slots[k].state.compare_exchange_strong(expected, kFilling)) return static_cast<int>(k);
  }
  return -1;
}

// Frees an armed slot; one the handler has taken stays (the handler ends the process).
template <class Slot>
void Free(Slot& slot) {
  int expected = kArmed;
  while (!slot.state.compare_exchange_weak(expected, kFree)) {
    if (expected == kTaken) sched_yield();
    expected = kArmed;
  }
}

// --- async-signal-safe from here on ---

struct DirectoryEntry64 {  // the record of getdents64(2)
  unsigned long long inode;
  long long offset;
  unsigned short length;
  unsigned char type;
  char name[1];
};

bool IsDotOrDotDot(const char* name) { return name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0')); }

// Removes `name` in the folder `parent` with everything in it; symbolic links are removed,
// not followed. Entries another thread adds meanwhile are caught by the later passes.
void RemoveTreeAt(int parent, const char* name, int depth) {
  if (::unlinkat(parent, name, 0) == 0 || errno == ENOENT) return;
  if (depth >= kMaxDepth) return;
  const int folder = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (folder < 0) return;
  for (int pass = 0; pass < 4; ++pass) {
    ::lseek(folder, 0, SEEK_SET);
    alignas(8) char buffer[2048];
    for (;;) {
      const long bytes = ::syscall(SYS_getdents64, folder, buffer, sizeof buffer);
      if (bytes <= 0) break;
      for (long at = 0; at < bytes;) {
        const auto* entry = reinterpret_cast<const DirectoryEntry64*>(buffer + at);
        at += entry->length;
        if (!IsDotOrDotDot(entry->name)) RemoveTreeAt(folder, entry->name, depth + 1);
      }
    }
    if (::unlinkat(parent, name, AT_REMOVEDIR) == 0 || errno == ENOENT) break;
  }
  ::close(folder);
}

void WriteText(const char* text) {
  std::size_t size = 0;
  while (text[size] != '\0') ++size;
  while (size > 0) {
    const ssize_t written = ::write(2, text, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;
    text += written;
    size -= static_cast<std::size_t>(written);
  }
}

void RemoveRegisteredFolders() {
  for (FolderSlot& slot : folder_slots)
    if (slot.state.load() == kTaken) RemoveTreeAt(AT_FDCWD, slot.folder, 0);
}

}  // namespace

EmergencyFolderRemoval::EmergencyFolderRemoval(const std::string& folder, const std::string& stop_message,
                                               const std::string& cases, const std::string& stop_message_with_cases,
                                               const std::vector<std::string>& created_parents) {
  slot_ = Claim(folder_slots);
  if (slot_ < 0) return;
  FolderSlot& slot = folder_slots[slot_];
  std::string parents;
  for (auto it = created_parents.rbegin(); it != created_parents.rend(); ++it) parents += *it + '\0';
  if (parents.size() + 1 > sizeof slot.parents) parents.clear();  // too many to hold: left, as after kill -9
  std::memcpy(slot.parents, parents.data(), parents.size());
  slot.parents[parents.size()] = '\0';
  if (!CopyText(slot.folder, sizeof slot.folder, folder) || !CopyText(slot.cases, sizeof slot.cases, cases) ||
      !CopyText(slot.message, sizeof slot.message, stop_message) ||
      !CopyText(slot.message_with_cases, sizeof slot.message_with_cases, stop_message_with_cases)) {
    slot.state.store(kFree);
    slot_ = -1;
    return;
  }
  slot.sequence = next_sequence.fetch_add(1);
  slot.state.store(kArmed);
}

EmergencyFolderRemoval::~EmergencyFolderRemoval() {
  if (slot_ >= 0) Free(folder_slots[slot_]);
}

EmergencyLockRelease::EmergencyLockRelease(const std::string& lock_file, int descriptor) {
  slot_ = Claim(lock_slots);
  if (slot_ < 0) return;
  LockSlot& slot = lock_slots[slot_];
  if (!CopyText(slot.file, sizeof slot.file, lock_file)) {
    slot.state.store(kFree);
    slot_ = -1;
    return;
  }
  slot.descriptor = descriptor;
  slot.state.store(kArmed);
}

EmergencyLockRelease::~EmergencyLockRelease() {
  if (slot_ >= 0) Free(lock_slots[slot_]);
}

void RegisterEmergencyProcessGroup(pid_t group) {
  for (std::atomic<pid_t>& slot : group_slots) {
    pid_t expected = 0;
    if (slot.compare_exchange_strong(expected, group)) return;
  }
}

void UnregisterEmergencyProcessGroup(pid_t group) {
  for (std::atomic<pid_t>& slot : group_slots) {
    pid_t expected = group;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

CleanupScope::CleanupScope() { cleanup_scopes.fetch_add(1); }
CleanupScope::~CleanupScope() { cleanup_scopes.fetch_sub(1); }

bool CleanupUnderway() { return cleanup_scopes.load() > 0; }

void EndAtOnceAfterCleanup(int signal, const char* signal_name) {
  // The plots first: gnuplot writes into the staging folder.
  for (std::atomic<pid_t>& slot : group_slots)
    if (const pid_t group = slot.load(); group > 0) ::kill(-group, SIGKILL);
  // Until they are gone: a gnuplot killed inside a system call finishes it (a file it was
  // creating would appear after the folder was removed). The group's leader is the child.
  for (std::atomic<pid_t>& slot : group_slots)
    if (const pid_t group = slot.load(); group > 0) {
      int status = 0;
      while (::waitpid(group, &status, 0) < 0 && errno == EINTR) {
      }
    }
  const FolderSlot* newest = nullptr;
  for (FolderSlot& slot : folder_slots) {
    int expected = kArmed;
    if (!slot.state.compare_exchange_strong(expected, kTaken)) continue;
    if (!newest || slot.sequence > newest->sequence) newest = &slot;
  }
  RemoveRegisteredFolders();
  // Another thread may have been writing a file into a folder just removed (its folder made
  // again by create_directories): a short pause, then once more.
  const timespec pause{0, 20 * 1000 * 1000};
  ::nanosleep(&pause, nullptr);
  RemoveRegisteredFolders();
  for (LockSlot& slot : lock_slots) {
    int expected = kArmed;
    if (!slot.state.compare_exchange_strong(expected, kTaken)) continue;
    struct stat open_file {}, named_file {};
    if (::fstat(slot.descriptor, &open_file) == 0 && ::lstat(slot.file, &named_file) == 0 &&
        open_file.st_dev == named_file.st_dev && open_file.st_ino == named_file.st_ino)
      ::unlink(slot.file);  // while still locked; the kernel releases the lock at the end
  }
  // The parent folders the runs made, once empty (the lock file lay in the innermost).
  for (FolderSlot& slot : folder_slots)
    if (slot.state.load() == kTaken)
      for (const char* parent = slot.parents; *parent != '\0';) {
        ::unlinkat(AT_FDCWD, parent, AT_REMOVEDIR);  // fails, and keeps it, when not empty
        while (*parent != '\0') ++parent;
        ++parent;
      }
  if (StatusLineOpen()) WriteText("\n");  // after "[k/n] KIND NAME ..."
  WriteText("clutchopt: stopped at once by a second ");
  WriteText(signal_name);
  if (newest) {
    struct stat cases {};
    WriteText(" ");
    WriteText(newest->cases[0] != '\0' && ::lstat(newest->cases, &cases) == 0 ? newest->message_with_cases : newest->message);
  } else {
    WriteText("; nothing was left behind");
  }
  WriteText("\n");
  ::_exit(128 + signal);
}

}  // namespace clutchopt
