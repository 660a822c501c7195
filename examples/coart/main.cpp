// The coart command-line tool: `coart <command> ...`; `coart --help` lists the commands.
#include "shared/player.hpp"
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/error.hpp>
#include <coart/io/write.hpp>
#include <coart/version.hpp>

#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

namespace {
/// A signal that ends the tool (Ctrl-C, kill, a closed pipe, a timer, a file-size limit) first
/// removes the temporaries of the outputs being written (and ends a helper program the tool
/// runs), then ends it as the signal would.
extern "C" void remove_temporaries_and_die(int sig) {
  if (const pid_t child = coart::tool::child_process; child > 0) ::kill(child, SIGTERM);
  coart::remove_output_temporaries();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// The edit distance of `a` and `b`: insertions, deletions, substitutions and swaps of two
/// neighbours (optimal string alignment).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// Whether the letters of `a` appear in `b` in order.
bool subsequence(const std::string& a, const std::string& b) {
  std::size_t k = 0;
  for (char c : b)
    if (k < a.size() && a[k] == c) ++k;
  return k == a.size();
}

/// The name among `names` nearest to `typed`, leading dashes aside: within 1 edit for up to 4
/// letters, 2 for up to 8, 3 beyond; of several as near, the one whose letters keep the order of
/// the typed ones (`txt`: `text`, not `ext`), else the one of the same first letter; or the one
/// name `typed` begins. "" when none is near enough or the tie stays.
std::string nearest(const std::string& typed, const std::vector<std::string>& names) {
  auto bare = [](const std::string& n) {
    return n.substr(std::min(n.find_first_not_of('-'), n.size()));
  };
  const std::string t = bare(typed);
  if (t.empty()) return "";
  const std::size_t limit = t.size() <= 4 ? 1 : t.size() <= 8 ? 2 : 3;
  std::size_t best_d = limit + 1;
  std::vector<std::string> best, prefixed;
  for (const auto& n : names) {
    const std::string b = bare(n);
    if (b.size() > t.size() && t.size() >= 3 && b.rfind(t, 0) == 0) prefixed.push_back(n);
    const std::size_t d = edit_distance(t, b);
    if (d < best_d) best.clear(), best_d = d;
    if (d == best_d && std::find(best.begin(), best.end(), n) == best.end()) best.push_back(n);
  }
  if (best_d <= limit && best_d < t.size()) {
    if (best.size() == 1) return best.front();
    std::vector<std::string> ordered, same_first;
    for (const auto& n : best) {
      const std::string b = bare(n);
      if (subsequence(t, b) || subsequence(b, t)) ordered.push_back(n);
      if (!b.empty() && b[0] == t[0]) same_first.push_back(n);
    }
    if (ordered.size() == 1) return ordered.front();
    if (same_first.size() == 1) return same_first.front();
    return "";
  }
  return prefixed.size() == 1 ? prefixed.front() : "";
}

/// For an argument the command line did not expect: the nearest option of the (sub)command it
/// was given to ("--txt: did you mean --text?"), or the nearest subcommand for a word; "" when
/// none is near.
std::string suggestion(CLI::App& app) {
  CLI::App* cmd = &app;
  while (!cmd->get_subcommands().empty()) cmd = cmd->get_subcommands().front();
  std::vector<std::string> options, commands;
  for (const CLI::Option* o : cmd->get_options()) {
    for (const auto& l : o->get_lnames()) options.push_back("--" + l);
    for (const auto& n : o->get_snames()) options.push_back("-" + n);
  }
  for (const CLI::App* sub : cmd->get_subcommands([](CLI::App*) { return true; }))
    commands.push_back(sub->get_name());
  std::string hints;
  for (const auto& arg : app.remaining(true)) {
    const bool option = arg.size() > 1 && arg[0] == '-';
    const std::string typed = option ? arg.substr(0, arg.find('=')) : arg;
    const std::string near = nearest(typed, option ? options : commands);
    if (near.empty() || near == typed) continue;
    hints += (hints.empty() ? "" : "; ") + typed + ": did you mean " + near + "?";
  }
  return hints;
}
}  // namespace

int main(int argc, char** argv) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGUSR1, SIGUSR2, SIGALRM, SIGXFSZ})
    std::signal(sig, remove_temporaries_and_die);
  CLI::App app{
      "coart: learn compact speech co-articulation models from motion capture, and "
      "synthesize speech animation from timed phones and key shapes"};
  app.set_version_flag("--version", std::string("coart ") + coart::version_string);
  app.require_subcommand(0, 1);
  std::vector<coart::tool::Action> actions{
      coart::tool::add_inspect(app), coart::tool::add_learn(app), coart::tool::add_sweep(app),
      coart::tool::add_info(app),    coart::tool::add_eval(app),  coart::tool::add_cv(app),
      coart::tool::add_synth(app),   coart::tool::add_rig(app),   coart::tool::add_say(app),
      coart::tool::add_report(app),  coart::tool::add_align(app), coart::tool::add_animate(app),
      coart::tool::add_preview(app), coart::tool::add_live(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // the tool's own form: "coart: ..." and exit 1, as for every other error; a coart error
    // raised while an option was read (a file it names) says "coart: " once, and no --help
    std::string m = e.what();
    // an unknown option may be why (a required option mistyped): name the nearest
    if (const std::string hint = suggestion(app); !hint.empty()) m += " (" + hint + ")";
    bool from_coart = false;
    for (std::size_t at; (at = m.find("coart: ")) != std::string::npos; from_coart = true)
      m.erase(at, 7);
    std::fprintf(stderr, "coart: %s\n%s", coart::printable_message(m).c_str(),
                 from_coart ? "" : "Run with --help for more information.\n");
    return 1;
  }
  // what the command printed must reach standard output: a full disk or a closed stdout is an
  // error, not exit 0
  auto flushed = [](int rc) {
    std::cout.flush();
    if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
      std::fprintf(stderr, "coart: cannot write to standard output: %s\n",
                   errno ? std::strerror(errno) : "write failed");
      return 1;
    }
    return rc;
  };
  try {
    for (auto& action : actions)
      if (int rc = action(); rc >= 0) return flushed(rc);
    std::printf("%s", app.help().c_str());
    return flushed(0);
  } catch (const coart::Error& e) {
    std::fprintf(stderr, "%s\n", coart::tool::in_tool_words(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "coart: out of memory: the input is too large for this machine\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coart: %s\n", coart::tool::in_tool_words(e.what()).c_str());
    return 1;
  }
}
