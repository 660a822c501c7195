// The coart command-line tool: `coart <command> ...`; `coart --help` lists the commands.
#include "commands.hpp"
#include "player.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/error.hpp>
#include <coart/io/write.hpp>
#include <coart/version.hpp>

#include <signal.h>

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
      coart::tool::add_preview(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // the tool's own form: "coart: ..." and exit 1, as for every other error; a coart error
    // raised while an option was read (a file it names) says "coart: " once, and no --help
    std::string m = e.what();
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
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "coart: out of memory: the input is too large for this machine\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coart: %s\n", e.what());
    return 1;
  }
}
