// `clutchopt section-keys [--write] [DOCS]` (hidden): the key tables of the docs generated from
// the section kinds' field lists (studies/section_key_docs.hpp). Without --write it checks
// that every table between its markers in DOCS/*.md equals the code's and exits 1 when one
// differs or has no page; with --write it rewrites those that differ.
#include <cstdio>
#include <memory>
#include <string>

#include "studies/cli/commands.hpp"
#include "studies/io/text.hpp"
#include "studies/section_key_docs.hpp"

namespace clutchopt {

void RegisterSectionKeysCommand(CLI::App& app) {
  auto* command = app.add_subcommand("section-keys", "check or rewrite the key tables of docs/*.md from the code");
  command->group("");  // for maintainers: not listed in --help
  struct Options {
    std::string docs = "docs";
    bool write = false;
    bool print = false;
  };
  auto o = std::make_shared<Options>();
  command->add_option("docs", o->docs, "the docs folder (default: docs)");
  command->add_flag("--write", o->write, "rewrite the tables that differ");
  command->add_flag("--print", o->print, "print every generated table instead");
  command->callback([o] {
    if (o->print) {
      for (const auto& [kind, table] : GeneratedKeyTables()) std::printf("[[%s]]\n%s\n", kind.c_str(), table.c_str());
      return;
    }
    const KeyTablesInDocs found = CompareKeyTables(o->docs, o->write);
    for (const auto& table : found.differing)
      std::fprintf(stderr, "%s: %s\n", table.c_str(), o->write ? "rewritten from the code" : "differs from the code");
    for (const auto& kind : found.missing)
      std::fprintf(stderr, "[[%s]]: no page of %s holds its key table markers\n", kind.c_str(), MessageText(o->docs).c_str());
    if (!found.missing.empty() || (!o->write && !found.differing.empty())) throw CLI::RuntimeError(1);
  });
}

}  // namespace clutchopt
