// The coart command-line tool: `coart <command> ...`; `coart --help` lists the commands.
#include "commands.hpp"

#include <coart/core/error.hpp>
#include <coart/version.hpp>

#include <cstdio>
#include <exception>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{
      "coart: learn compact speech co-articulation models from motion capture, and "
      "synthesize speech animation from timed phones and key shapes"};
  app.set_version_flag("--version", std::string("coart ") + coart::version_string);
  app.require_subcommand(0, 1);
  std::vector<coart::tool::Action> actions{
      coart::tool::add_inspect(app), coart::tool::add_learn(app), coart::tool::add_sweep(app),
      coart::tool::add_info(app),    coart::tool::add_eval(app),  coart::tool::add_cv(app),
      coart::tool::add_synth(app),   coart::tool::add_rig(app),   coart::tool::add_say(app),
      coart::tool::add_report(app),  coart::tool::add_align(app), coart::tool::add_animate(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& action : actions)
      if (int rc = action(); rc >= 0) return rc;
    std::printf("%s", app.help().c_str());
    return 0;
  } catch (const coart::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coart: %s\n", e.what());
    return 1;
  }
}
