// SPDX-License-Identifier: MIT
// The documentation as a new user meets it: every fenced shell command in README.md and docs/*.md
// runs as written (with smaller sizes, listed below) and exits 0; every relative link, image and
// anchor resolves; every table is well formed.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::slurp;

const fs::path kSource = SEEDLINGS_SOURCE_DIR;

std::vector<fs::path> markdownFiles() {
  std::vector<fs::path> files = {kSource / "README.md"};
  for (const auto& e : fs::directory_iterator(kSource / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
    out.push_back(text.substr(start, nl - start));
  if (start < text.size()) out.push_back(text.substr(start));
  return out;
}

struct Command {
  std::string file;
  int line = 0;
  std::string text;  // continuation lines joined, comment stripped
};

// Drops a trailing "# comment" that is outside quotes.
std::string stripComment(const std::string& line) {
  char quote = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(line[i - 1])))) {
      return line.substr(0, i);
    }
  }
  return line;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Commands of the ```sh / ```bash / ```console blocks (other blocks are diagrams, JSON, ...).
std::vector<Command> fencedCommands(const fs::path& file) {
  std::vector<Command> out;
  const std::vector<std::string> ls = lines(slurp(file));
  bool inShell = false, inOther = false;
  std::string pending;
  int pendingLine = 0;
  for (size_t i = 0; i < ls.size(); ++i) {
    const std::string t = trim(ls[i]);
    if (t.rfind("```", 0) == 0) {
      if (inShell || inOther) {
        inShell = inOther = false;
      } else {
        const std::string lang = trim(t.substr(3));
        (lang == "sh" || lang == "bash" || lang == "console" || lang == "shell" ? inShell : inOther) = true;
      }
      continue;
    }
    if (!inShell) continue;
    std::string body = trim(stripComment(ls[i]));
    if (body.rfind("$ ", 0) == 0) body = body.substr(2);
    if (body.empty() && pending.empty()) continue;
    if (pending.empty()) pendingLine = int(i + 1);
    const bool continues = !body.empty() && body.back() == '\\';
    if (continues) body.pop_back();
    pending += (pending.empty() ? "" : " ") + trim(body);
    if (!continues) {
      out.push_back({fs::relative(file, kSource).string(), pendingLine, pending});
      pending.clear();
    }
  }
  return out;
}

// Commands not run, each with its reason. Everything else must be a seedlings-cli command.
const std::vector<std::pair<std::string, std::string>> kSkipped = {
    {"./run.sh", "installs packages, builds, opens the GUI or renders out/; .ci/run and users run it"},
    {"./test.sh", "the whole suite, this test included"},
    {"scripts/fuzz.sh", "long: a clang build and minutes of fuzzing; .ci/run runs a short one"},
    {"FUZZ_TARGETS=", "long: an hour of fuzzing"},
    {"scripts/sanitize.sh", "long: an ASan build and the whole suite; .ci/run runs it"},
    {"scripts/accuracy.sh", "long: the accuracy study on every shipped session, and it rewrites assets/"},
    {"build/app/seedlings-cli tune assets/tune/phantom_sweep.json",
     "long: the shipped sweep (minutes); CliGrow.TuneShards* run the same command on a small spec"},
    {"scripts/slurm-tune.sh", "needs a Slurm cluster; the cluster test (tests/cluster) runs it on a single-node Slurm"},
    {"D=", "cluster.md's sbatch lines: they need a Slurm cluster"},
    {"A=$(sbatch", "cluster.md's sbatch lines: they need a Slurm cluster"},
    {"R=$(sbatch", "cluster.md's sbatch lines: they need a Slurm cluster"},
    {"sbatch ", "cluster.md's sbatch lines: they need a Slurm cluster"},
    {"scripts/slurm-local.sh", "starts Slurm daemons; the cluster test (tests/cluster) does"},
    {"build/app/seedlings-cli batch LIST.txt", "LIST.txt is the reader's own; CliBatch.* run batch on small lists"},
    {"build/app/seedlings ", "the GUI: needs a display; the gui_workbench test drives it under Xvfb"},
    {"build/app/seedlings\t", "the GUI"},
};

// Smaller sizes for each subcommand: an option the command already has gets this value instead,
// any other is appended (--set is appended, so it wins over the session's value).
using Substitutions = std::vector<std::pair<std::string, std::string>>;
const Substitutions kSmallImage = {{"--set", "/camera/width=48"}, {"--set", "/camera/height=48"}};
const std::map<std::string, Substitutions> kSmaller = {
    {"info", {}},
    {"render", kSmallImage},
    {"cache-stats", kSmallImage},
    {"session", {}},
    {"bench", {kSmallImage[0], kSmallImage[1], {"--repeats", "1"}}},
    {"bench-grow", {kSmallImage[0], kSmallImage[1], {"--frames", "2"}, {"--jumps", "2"}}},
    {"grow", kSmallImage},
    {"accuracy", {{"--size", "16"}, {"--repeats", "1"}}},
    {"scaling", {{"--quick", ""}}},
    {"tune", {}},
    {"tf", {}},
};

std::string smaller(std::string command, const Substitutions& subs) {
  for (const auto& [option, value] : subs) {
    const size_t at = (command + " ").find(" " + option + " ");
    if (option == "--set" || at == std::string::npos) {
      command += " " + option + (value.empty() ? "" : " " + value);
    } else if (!value.empty()) {  // replace the word after the option
      const size_t start = at + option.size() + 2, end = command.find(' ', start);
      command.replace(start, end == std::string::npos ? std::string::npos : end - start, value);
    }
  }
  return command;
}

std::string skipReason(const std::string& command) {
  if (command == "build/app/seedlings") return "the GUI: needs a display";
  for (const auto& [prefix, reason] : kSkipped)
    if (command.rfind(prefix, 0) == 0) return reason;
  return "";
}

TEST(Docs, EveryFencedCommandRunsAsWritten) {
  const fs::path dir = testing::cliTestDir("seedlings_docs_test_", true);
  // The commands are written for the repository root: a folder that looks like it.
  fs::create_directory_symlink(kSource / "assets", dir / "assets");
  fs::create_directories(dir / "build" / "app");
  fs::create_symlink(SEEDLINGS_CLI, dir / "build" / "app" / "seedlings-cli");
  int ran = 0;
  for (const fs::path& file : markdownFiles())
    for (const Command& c : fencedCommands(file)) {
      SCOPED_TRACE(c.file + ":" + std::to_string(c.line) + ": " + c.text);
      if (const std::string reason = skipReason(c.text); !reason.empty()) {
        std::printf("skipped %s:%d %s (%s)\n", c.file.c_str(), c.line, c.text.c_str(), reason.c_str());
        continue;
      }
      const std::string cli = "build/app/seedlings-cli ";
      ASSERT_EQ(c.text.rfind(cli, 0), 0u) << "not a seedlings-cli command: add it to kSkipped with a reason";
      const std::string sub = c.text.substr(cli.size(), c.text.find(' ', cli.size()) - cli.size());
      ASSERT_TRUE(kSmaller.count(sub)) << "unknown subcommand " << sub << ": add its small sizes to kSmaller";
      const std::string command = smaller(c.text, kSmaller.at(sub));
      std::printf("running %s:%d %s\n", c.file.c_str(), c.line, command.c_str());
      const std::string shell = "cd \"" + dir.string() + "\" && " + command + " >\"" + (dir / "stdout").string() +
                                "\" 2>\"" + (dir / "stderr").string() + "\"";
      const int status = std::system(shell.c_str());
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir / "stderr");
      ++ran;
    }
  EXPECT_GE(ran, 8) << "the README alone has eight seedlings-cli commands";
}

// GitHub's heading anchors: lower case, punctuation but '-' and '_' dropped, spaces to '-',
// repeats numbered.
std::set<std::string> anchors(const fs::path& file) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  bool fence = false;
  for (const std::string& l : lines(slurp(file))) {
    if (trim(l).rfind("```", 0) == 0) fence = !fence;
    if (fence || l.empty() || l[0] != '#') continue;
    std::string heading = trim(l.substr(l.find_first_not_of('#')));
    std::string slug;
    for (unsigned char c : heading) {
      if (std::isalnum(c) || c == '-' || c == '_')
        slug += char(std::tolower(c));
      else if (c == ' ')
        slug += '-';
    }
    const int n = seen[slug]++;
    out.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
  }
  return out;
}

// Markdown text outside fences and code spans, with its line numbers.
std::vector<std::pair<int, std::string>> proseLines(const fs::path& file) {
  std::vector<std::pair<int, std::string>> out;
  bool fence = false;
  int n = 0;
  for (const std::string& l : lines(slurp(file))) {
    ++n;
    if (trim(l).rfind("```", 0) == 0) {
      fence = !fence;
      continue;
    }
    if (fence) continue;
    out.emplace_back(n, std::regex_replace(l, std::regex("`[^`]*`"), "``"));
  }
  return out;
}

TEST(Docs, RelativeLinksImagesAndAnchorsResolve) {
  const std::regex link(R"(\[[^\]]*\]\(([^)\s]+)(\s+"[^"]*")?\))");
  int checked = 0;
  for (const fs::path& file : markdownFiles())
    for (const auto& [n, text] : proseLines(file))
      for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
        const std::string target = (*it)[1];
        if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target.rfind("mailto:", 0) == 0)
          continue;
        const std::string where = fs::relative(file, kSource).string() + ":" + std::to_string(n) + ": " + target;
        const size_t hash = target.find('#');
        const std::string path = target.substr(0, hash);
        const fs::path resolved = path.empty() ? file : (file.parent_path() / path).lexically_normal();
        EXPECT_TRUE(fs::exists(resolved)) << where << ": no such file";
        if (hash != std::string::npos && fs::exists(resolved)) {
          ASSERT_EQ(resolved.extension(), ".md") << where << ": an anchor into a file that is not markdown";
          EXPECT_TRUE(anchors(resolved).count(target.substr(hash + 1))) << where << ": no such heading";
        }
        ++checked;
      }
  EXPECT_GE(checked, 10);
}

// A table is a header row, a delimiter row, then rows with no blank line among them (a blank line
// ends it, and the rows after it render as raw pipes).
TEST(Docs, TablesAreWellFormed) {
  const std::regex delimiter(R"(^\s*\|(\s*:?-+:?\s*\|)+\s*$)");
  int tables = 0;
  for (const fs::path& file : markdownFiles()) {
    const std::vector<std::pair<int, std::string>> ls = proseLines(file);
    for (size_t i = 0; i < ls.size(); ++i) {
      const bool row = trim(ls[i].second).rfind('|', 0) == 0;
      const bool afterRow = i > 0 && trim(ls[i - 1].second).rfind('|', 0) == 0;
      if (!row || afterRow) continue;
      ++tables;
      EXPECT_TRUE(i + 1 < ls.size() && std::regex_match(ls[i + 1].second, delimiter))
          << fs::relative(file, kSource).string() << ":" << ls[i].first
          << ": a table row without a header and delimiter row above it (a blank line inside a table?)";
    }
  }
  EXPECT_GE(tables, 4);
}

}  // namespace
}  // namespace seed
