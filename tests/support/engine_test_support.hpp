// Helpers for the study engine's tests: unique temporary folders, child processes with exact
// exit statuses, and the cases table of a cases.sqlite as text (doubles as hex floats, so two
// dumps are equal exactly when the stored bits are).
#pragma once

#include <sqlite3.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace engine_test {
namespace fs = std::filesystem;

// The engine tests' names for tests/support/temporary_directory.hpp and text_file.hpp.
inline fs::path MakeTempFolder(const std::string& name) { return clutchopt::testing::MakeTemporaryDirectory(name); }
inline void WriteText(const fs::path& path, const std::string& text) { clutchopt::testing::WriteTextFile(path, text); }
inline std::string ReadText(const fs::path& path) { return clutchopt::testing::ReadTextFile(path); }

/// Starts `argv` in `folder` with stdout and stderr into `log`; returns the child's pid.
inline pid_t Spawn(const std::vector<std::string>& argv, const fs::path& folder, const fs::path& log) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (::chdir(folder.c_str()) != 0) ::_exit(126);
    const int file = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (file < 0) ::_exit(126);
    ::dup2(file, 1);
    ::dup2(file, 2);
    ::close(file);
    std::vector<char*> args;
    for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

/// Raw wait status of the child.
inline int Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return status;
}

/// Runs `argv` to its end; returns the exit code (-1 when it did not exit normally) and
/// leaves stdout+stderr in `log`.
inline int Run(const std::vector<std::string>& argv, const fs::path& folder, const fs::path& log) {
  const int status = Wait(Spawn(argv, folder, log));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs one query on a database opened read-only; rows as text, fields separated by '|',
/// REAL values as hex floats (%a), NULL as "NULL". Throws when the database cannot be read.
inline std::vector<std::string> Query(const fs::path& database, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(database.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + database.string());
  }
  sqlite3_busy_timeout(db, 5000);
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(message + " in " + sql);
  }
  std::vector<std::string> rows;
  int status = 0;
  while ((status = sqlite3_step(statement)) == SQLITE_ROW) {
    std::string row;
    for (int k = 0; k < sqlite3_column_count(statement); ++k) {
      if (k) row += "|";
      switch (sqlite3_column_type(statement, k)) {
        case SQLITE_NULL: row += "NULL"; break;
        case SQLITE_FLOAT: {
          char text[64];
          std::snprintf(text, sizeof text, "%a", sqlite3_column_double(statement, k));
          row += text;
          break;
        }
        default: row += reinterpret_cast<const char*>(sqlite3_column_text(statement, k));
      }
    }
    rows.push_back(row);
  }
  const bool ok = status == SQLITE_DONE;
  const std::string message = sqlite3_errmsg(db);
  sqlite3_finalize(statement);
  sqlite3_close(db);
  if (!ok) throw std::runtime_error(message + " in " + sql);
  return rows;
}

/// Every column of `cases` except seconds and worker, ordered by section and case id.
inline std::vector<std::string> DumpCases(const fs::path& database) {
  std::string columns;
  for (const auto& row : Query(database, "SELECT name FROM pragma_table_info('cases')"))
    if (row != "seconds" && row != "worker") columns += (columns.empty() ? "\"" : ", \"") + row + "\"";
  return Query(database, "SELECT " + columns + " FROM cases ORDER BY section, case_id");
}

}  // namespace engine_test
