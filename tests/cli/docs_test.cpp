// The documentation's commands match the tool (issue 21, item 7): every `loopdyn COMMAND ...
// --option` in README.md and docs/*.md, in code blocks and inline code, names an option that
// `loopdyn COMMAND --help` lists. A renamed option (--singularity for --singular-threshold) or one
// the docs promise but the tool lacks fails here, with the file and line.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::test::lines;
using loopdyn::test::slurp;

fs::path temp_dir() { return loopdyn::test::process_temp_dir("loopdyn_docs_test"); }

/// The subcommands `loopdyn --help` lists.
std::set<std::string> commands() {
  const loopdyn::test::CliRun r = loopdyn::test::run_cli("--help", temp_dir());
  std::set<std::string> out;
  bool in = false;
  for (const std::string& line : lines(r.out)) {
    if (line.rfind("Subcommands:", 0) == 0) in = true;
    else if (in && line.size() > 2 && line[0] == ' ' && line[1] == ' ' && line[2] != ' ')
      out.insert(line.substr(2, line.find(' ', 2) - 2));
  }
  return out;
}

/// The options (--name) `loopdyn COMMAND --help` lists.
std::set<std::string> options_of(const std::string& command) {
  const loopdyn::test::CliRun r = loopdyn::test::run_cli(command + " --help", temp_dir());
  std::set<std::string> out;
  static const std::regex opt(R"((?:^|[\s,])(--[a-z][a-z0-9-]*))");
  for (const std::string& line : lines(r.out)) {
    // only the option column: the first words of the line, before the description
    const std::string head = line.substr(0, std::min<size_t>(line.size(), 30));
    for (auto it = std::sregex_iterator(head.begin(), head.end(), opt); it != std::sregex_iterator(); ++it)
      out.insert((*it)[1]);
  }
  return out;
}

struct Use {
  std::string file;
  int line = 0;
  std::string command, option, text;
};

/// Every `loopdyn COMMAND` of a Markdown text with the options that follow it in the same command:
/// in a fenced code block the rest of the line (joined with the next when it ends in `\`), up to a
/// shell separator (| && ; or a comment); in prose the rest of the inline code span.
std::vector<Use> uses(const std::string& file, const std::string& text, const std::set<std::string>& known) {
  std::vector<Use> out;
  static const std::regex call(R"((?:^|[\s/(`$])loopdyn ([a-z][a-z-]*))");
  static const std::regex opt(R"((?:^|[\s\[(|])(--[a-z][a-z0-9-]*))");
  const std::vector<std::string> all = lines(text);
  bool fenced = false;
  auto scan = [&](const std::string& segment, int line_no) {
    for (auto it = std::sregex_iterator(segment.begin(), segment.end(), call); it != std::sregex_iterator(); ++it) {
      const std::string command = (*it)[1];
      if (!known.count(command)) continue;
      std::string rest = segment.substr(static_cast<size_t>(it->position(0) + it->length(0)));
      // this command only: up to the next loopdyn call or a shell separator
      for (const char* stop : {" loopdyn ", "/loopdyn ", " | ", " && ", "; ", " # ", " || "})
        if (const size_t p = rest.find(stop); p != std::string::npos) rest = rest.substr(0, p);
      for (auto o = std::sregex_iterator(rest.begin(), rest.end(), opt); o != std::sregex_iterator(); ++o)
        out.push_back({file, line_no, command, (*o)[1], segment});
    }
  };
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string& line = all[i];
    if (line.compare(std::min(line.size(), line.find_first_not_of(' ')), 3, "```") == 0) {  // a fence, maybe indented
      fenced = !fenced;
      continue;
    }
    if (fenced) {
      std::string joined = line;
      const int at = static_cast<int>(i) + 1;
      while (!joined.empty() && joined.back() == '\\' && i + 1 < all.size())
        joined = joined.substr(0, joined.size() - 1) + " " + all[++i];
      // a command line, not the output of one (whose text may quote a command)
      const std::string trimmed = joined.substr(std::min(joined.size(), joined.find_first_not_of(" $")));
      if (trimmed.find("loopdyn ") == std::string::npos || trimmed.rfind("# ", 0) == 0) continue;
      scan(joined, at);
    } else {
      // inline code spans
      for (size_t a = line.find('`'); a != std::string::npos;) {
        const size_t b = line.find('`', a + 1);
        if (b == std::string::npos) break;
        std::string span = line.substr(a + 1, b - a - 1);
        // `identify --validate`: a span that starts with a command's name is that command
        const std::string first = span.substr(0, span.find(' '));
        if (known.count(first) && span.size() > first.size()) span = "loopdyn " + span;
        scan(span, static_cast<int>(i) + 1);
        a = line.find('`', b + 1);
      }
    }
  }
  return out;
}

}  // namespace

TEST(Docs, EveryDocumentedOptionExistsInTheCommandsHelp) {
  const std::set<std::string> known = commands();
  ASSERT_GE(known.size(), 10u) << "loopdyn --help lists the subcommands";
  std::map<std::string, std::set<std::string>> help;
  for (const std::string& c : known) help[c] = options_of(c);
  ASSERT_TRUE(help["excite"].count("--singular-threshold"));  // the parser reads the option column
  std::vector<fs::path> files = {fs::path(LOOPDYN_SOURCE_DIR) / "README.md"};
  for (const auto& e : fs::directory_iterator(fs::path(LOOPDYN_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  size_t checked = 0;
  for (const fs::path& f : files) {
    const std::string rel = fs::relative(f, LOOPDYN_SOURCE_DIR).string();
    for (const Use& u : uses(rel, slurp(f), known)) {
      ++checked;
      EXPECT_TRUE(help[u.command].count(u.option))
          << u.file << ":" << u.line << ": `loopdyn " << u.command << "` has no option " << u.option << " (loopdyn "
          << u.command << " --help)\n  in: " << u.text;
    }
  }
  EXPECT_GT(checked, 80u) << "the docs' commands were found";
}

// The extraction itself, on a made-up text: a block with a continued line and a pipe, inline
// code, a comment, an unknown word after loopdyn, a span that starts with a command's name. A
// block's line of output that quotes a command is read as one (the docs' quotes are real).
TEST(Docs, TheExtractionFindsCommandsAndTheirOptions) {
  const std::string text =
      "Run `loopdyn excite R --out x.csv --seed 2` or `loopdyn --version`.\n"
      "```\n"
      "$ loopdyn identify R rec.csv \\\n"
      "    --method wls | tee log --not-this\n"
      "# loopdyn check R --comment\n"
      "lifting four-bar: loopdyn codegen output --option-in-output\n"
      "```\n"
      "A `--json` alone, and `loopdyn regressor` then `--q` apart; `check --loops circles`, `view` alone.\n";
  const std::vector<Use> u = uses("t.md", text, {"excite", "identify", "check", "codegen", "regressor"});
  std::vector<std::string> got;
  for (const Use& x : u) got.push_back(x.command + " " + x.option + " " + std::to_string(x.line));
  EXPECT_EQ(got, (std::vector<std::string>{"excite --out 1", "excite --seed 1", "identify --method 3",
                                           "codegen --option-in-output 6", "check --loops 8"}));
}
