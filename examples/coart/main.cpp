// The coart command-line tool.
#include <coart/coart.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{
      "coart: learn compact speech co-articulation models from motion capture, and "
      "synthesize speech animation from timed phones and key shapes"};
  app.set_version_flag("--version", std::string("coart ") + coart::version_string);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.get_subcommands().empty()) {
      std::printf("%s", app.help().c_str());
      return 0;
    }
  } catch (const coart::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coart: %s\n", e.what());
    return 1;
  }
  return 0;
}
