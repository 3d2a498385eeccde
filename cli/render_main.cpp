// gransph-render: the renderer on its own (the gransph CLI offers the same as `gransph render`).
#include "options.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"gransph-render: PNG sequences of a gransph run coloured by plastic strain and speed"};
  gransph::render::Options opts;
  gransph::cli::add_render_options(app, opts);
  app.add_flag("-q,--quiet", opts.quiet, "Print nothing but errors");
  CLI11_PARSE(app, argc, argv);
  try {
    return gransph::render::run(opts);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gransph-render: error: %s\n", e.what());
    return 1;
  }
}
