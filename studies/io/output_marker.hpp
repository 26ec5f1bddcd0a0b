// The marker file `.clutchopt-output` that every output folder of clutchopt carries, and the
// list of what clutchopt wrote into the folder, recorded in it.
//
// The marker is JSON: tool, version, written_by (the command), a note, and `entries`: every
// file and folder clutchopt wrote into the folder, as paths relative to it with '/' between
// components, folders ending in '/', sorted bytewise, the marker itself left out. It holds no
// time or process id, so re-running a shipped study writes the same marker. Before a marked
// folder is replaced as a whole, its tree is walked: an entry not in the list was put there
// by someone else (a notes file, a copied *.sqlite) and replacing the folder would delete it,
// so the run is refused (RefuseEntriesNotWritten). A marker without `entries` (written by a
// clutchopt before 2026-12-25) says nothing about the files: such a folder is replaced as a
// whole, as before. See docs/reliability.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace clutchopt {

/// Name of the marker file inside every output folder clutchopt writes.
inline constexpr const char* kOutputMarkerName = ".clutchopt-output";

/// Every entry below `folder` (symbolic links not followed, listed as entries themselves):
/// relative paths with '/', folders ending in '/', sorted bytewise; the marker at the top is
/// left out. Throws std::runtime_error when a folder in the tree cannot be read.
std::vector<std::string> OutputEntries(const std::filesystem::path& folder);

/// The marker's text (JSON, 2-space indented, ending in a newline) for a folder written by
/// `written_by` ("clutchopt study fig13") holding `entries` (OutputEntries).
std::string OutputMarkerText(const std::string& written_by, const std::vector<std::string>& entries);

/// The list of entries recorded in the marker of `folder`; nullopt for a marker without one
/// (an older clutchopt's). Throws InputError naming the marker when it is not JSON or its
/// `entries` is not a list of relative paths (then nothing can be said about the folder).
std::optional<std::vector<std::string>> RecordedOutputEntries(const std::filesystem::path& folder);

/// The marker of `folder` with `entry` added to its list (kept sorted), as text to write;
/// nullopt when the marker has no list or already lists it. For `clutchopt page`, which adds
/// index.html to a finished folder.
std::optional<std::string> OutputMarkerWithEntry(const std::filesystem::path& folder, const std::string& entry);

/// Throws InputError "output folder 'F': holds 'F/notes.sqlite', which clutchopt did not write
/// ..." when the tree of the marked folder `folder` holds an entry its marker does not list
/// (the first one in sorted order, and how many more; a folder not listed counts as one, its
/// contents not walked). Nothing for a marker without a list. Also throws InputError when the
/// tree cannot be read (what it holds cannot be told).
void RefuseEntriesNotWritten(const std::filesystem::path& folder);

}  // namespace clutchopt
