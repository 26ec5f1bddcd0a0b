#include "studies/io/output_marker.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

// A marker is a few hundred bytes plus one line per file written (a study writes tens to a
// few thousand files); anything larger is not clutchopt's.
constexpr std::uintmax_t kMaxMarkerBytes = 16u << 20;

// The entry of `path` (below `folder`) as the list records it: relative, '/', a folder with '/'.
std::string EntryName(const fs::path& path, const fs::path& folder, bool is_folder) {
  return path.lexically_relative(folder).generic_string() + (is_folder ? "/" : "");
}

// What an unreadable marker or list means for the run: nothing can be told about the folder.
[[noreturn]] void RefuseMarker(const fs::path& marker, const std::string& problem) {
  throw InputError(PathInMessage(marker.string()) + ": " + problem +
                   "; clutchopt cannot tell what it wrote into the folder and replaces nothing; allowed: the marker "
                   "clutchopt wrote: remove the folder yourself or choose another output folder");
}

// The marker of `folder` parsed (InputError when it cannot be read or is not a JSON object).
Json ReadMarker(const fs::path& folder) {
  const fs::path marker = folder / kOutputMarkerName;
  std::error_code error;
  const std::uintmax_t size = fs::file_size(marker, error);
  if (error) RefuseMarker(marker, "cannot be read (" + error.message() + ")");
  if (size > kMaxMarkerBytes) RefuseMarker(marker, std::to_string(size) + " bytes, more than a marker holds");
  std::ifstream in(marker, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) RefuseMarker(marker, "cannot be read");
  Json parsed = Json::parse(text, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object()) RefuseMarker(marker, "not a JSON object");
  return parsed;
}

// The list of a parsed marker, checked: strings, relative, no '.' or '..' component.
std::optional<std::vector<std::string>> ListOf(const Json& marker, const fs::path& folder) {
  const auto found = marker.find("entries");
  if (found == marker.end()) return std::nullopt;
  const fs::path marker_path = folder / kOutputMarkerName;
  if (!found->is_array()) RefuseMarker(marker_path, "entries: not a list");
  std::vector<std::string> entries;
  for (const Json& entry : *found) {
    if (!entry.is_string()) RefuseMarker(marker_path, "entries: holds " + entry.dump() + ", not a path");
    const std::string path = entry.get<std::string>();
    const fs::path as_path(path);
    bool plain = !path.empty() && !as_path.is_absolute();
    for (const auto& component : as_path) plain = plain && component != "." && component != "..";
    if (!plain) RefuseMarker(marker_path, "entries: holds '" + EscapedForMessage(path) + "', not a path inside the folder");
    entries.push_back(path);
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

}  // namespace

std::vector<std::string> OutputEntries(const fs::path& folder) {
  std::vector<std::string> entries;
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::none, error), end; !error && it != end;
       it.increment(error)) {
    const bool is_folder = it->symlink_status(error).type() == fs::file_type::directory;
    const std::string entry = EntryName(it->path(), folder, is_folder);
    if (entry != kOutputMarkerName) entries.push_back(entry);
  }
  if (error) throw std::runtime_error("cannot list the folder '" + folder.string() + "': " + error.message());
  std::sort(entries.begin(), entries.end());
  return entries;
}

std::string OutputMarkerText(const std::string& written_by, const std::vector<std::string>& entries) {
  const Json marker = {{"tool", "clutchopt"},
                       {"version", kVersion},
                       {"written_by", written_by},
                       {"note", "clutchopt wrote this folder and may replace it when the same command runs again; "
                                "delete this file to keep clutchopt from ever replacing or deleting the folder"},
                       {"entries", entries}};
  return marker.dump(2) + "\n";
}

std::optional<std::vector<std::string>> RecordedOutputEntries(const fs::path& folder) {
  return ListOf(ReadMarker(folder), folder);
}

std::optional<std::string> OutputMarkerWithEntry(const fs::path& folder, const std::string& entry) {
  Json marker = ReadMarker(folder);
  auto entries = ListOf(marker, folder);
  if (!entries || std::binary_search(entries->begin(), entries->end(), entry)) return std::nullopt;
  entries->insert(std::upper_bound(entries->begin(), entries->end(), entry), entry);
  marker["entries"] = *entries;
  return marker.dump(2) + "\n";
}

void RefuseEntriesNotWritten(const fs::path& folder) {
  const auto listed = RecordedOutputEntries(folder);
  if (!listed) return;  // an older clutchopt's marker: the folder is replaced as a whole
  std::vector<std::string> unlisted;
  std::error_code error;
  fs::recursive_directory_iterator it(folder, fs::directory_options::none, error), end;
  for (; !error && it != end; it.increment(error)) {
    const bool is_folder = it->symlink_status(error).type() == fs::file_type::directory;
    const std::string entry = EntryName(it->path(), folder, is_folder);
    if (entry == kOutputMarkerName || std::binary_search(listed->begin(), listed->end(), entry)) continue;
    unlisted.push_back(entry);
    if (is_folder) it.disable_recursion_pending();  // the folder counts once, whatever it holds
  }
  const std::string what = "output folder '" + folder.string() + "': ";
  if (error)
    throw InputError(what + "cannot read its tree to check that it holds only what clutchopt wrote (" + error.message() +
                     "); nothing was changed; allowed: a folder this user may read: make it readable, remove it "
                     "yourself, or choose another output folder");
  if (unlisted.empty()) return;
  const std::string first = *std::min_element(unlisted.begin(), unlisted.end());
  const bool is_folder = first.ends_with('/');
  const std::string shown = "'" + (folder / first.substr(0, first.size() - (is_folder ? 1 : 0))).string() + "'";
  const std::size_t more = unlisted.size() - 1;
  throw InputError(what + "holds " + (is_folder ? "the folder " : "") + shown + ", which clutchopt did not write (its " +
                   kOutputMarkerName + " does not list it)" +
                   (more > 0 ? ", and " + std::to_string(more) + " more entr" + (more == 1 ? "y" : "ies") + " clutchopt did not write" : "") +
                   "; replacing the folder would delete " + (more > 0 ? "them" : "it") +
                   "; nothing was changed; allowed: a folder that holds only what clutchopt wrote into it: move " + shown +
                   (more > 0 ? " and the others" : "") + " out of the folder or delete " + (more > 0 ? "them" : "it") +
                   ", then run again");
}

}  // namespace clutchopt
