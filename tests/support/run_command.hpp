// Runs a command line and reports how it ended, exactly: the exit code when it exited,
// the signal when it was killed (a crash must never pass as "some non-zero status"), and
// what it wrote to stdout and stderr.
//
// The command is run by /bin/sh as `exec COMMAND`, so the shell is replaced by the
// program and a signal that kills the program is seen here (not turned into the shell's
// exit code 128 + n). Hand-written on POSIX fork/exec/poll: the C++ standard library has
// no process API, and std::system reports only the raw wait status.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace clutchopt::testing {

struct CommandResult {
  int exit_code = -1;     ///< WEXITSTATUS when the process exited normally, else -1
  bool signalled = false; ///< killed by a signal (crash, abort, sanitizer abort)
  int signal_number = 0;  ///< WTERMSIG when signalled
  std::string stdout_text;
  std::string stderr_text;
};

/// Runs `command` (shell syntax, one command: it is exec'd) in working_directory (the
/// current one when empty) with stdin from /dev/null.
inline CommandResult RunCommand(const std::string& command, const std::filesystem::path& working_directory = {}) {
  const std::string shell_command = "exec " + command;  // built before fork: the child only calls async-signal-safe functions
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("RunCommand: pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("RunCommand: fork failed");
  if (pid == 0) {
    if (!working_directory.empty() && chdir(working_directory.c_str()) != 0) _exit(127);
    const int null_input = open("/dev/null", O_RDONLY);
    if (null_input >= 0) dup2(null_input, STDIN_FILENO);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(err_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[1]);
    execl("/bin/sh", "sh", "-c", shell_command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  CommandResult result;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* texts[2] = {&result.stdout_text, &result.stderr_text};
  int open_pipes = 2;
  char buffer[4096];
  while (open_pipes > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t n = read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        texts[k]->append(buffer, static_cast<std::size_t>(n));
      } else {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_pipes;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    result.signalled = true;
    result.signal_number = WTERMSIG(status);
  }
  return result;
}

/// Single-quotes a path or argument for the shell.
inline std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace clutchopt::testing
