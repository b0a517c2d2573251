#include "options.hpp"

#include <charconv>
#include <stdexcept>
#include <string_view>

namespace insitu_demo {
namespace {

template <class T>
T parse_number(std::string_view flag, std::string_view text, T lowest, T highest) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !(value >= lowest && value <= highest))
    throw std::invalid_argument(std::string(flag) + " wants a number in [" + std::to_string(lowest) + ", " +
                                std::to_string(highest) + "], got '" + std::string(text) + "'");
  return value;
}

}  // namespace

DemoOptions parse_options(int argc, char** argv, std::string default_config) {
  DemoOptions o;
  o.config = std::move(default_config);
  for (int a = 1; a < argc; ++a) {
    const std::string_view flag = argv[a];
    if (flag == "--help" || flag == "-h") {
      o.help = true;
      continue;
    }
    if (flag == "--trap-fp") {
      o.trap_fp = true;
      continue;
    }
    if (a + 1 >= argc) throw std::invalid_argument("unknown flag or missing value: " + std::string(flag));
    const std::string_view value = argv[++a];
    if (flag == "--nodes") o.nodes = parse_number(flag, value, 4, 4096);
    else if (flag == "--steps") o.steps = parse_number(flag, value, 0, 100000000);
    else if (flag == "--courant") o.courant = parse_number(flag, value, 1e-6, 1.0);
    else if (flag == "--config") o.config = value;
    else if (flag == "--output") o.output = value;
    else throw std::invalid_argument("unknown flag: " + std::string(flag));
  }
  return o;
}

const char* usage() {
  return "usage: mpirun -np P insitu_demo [--nodes N] [--steps S] [--courant C] [--config FILE] [--output DIR]\n"
         "                               [--trap-fp]\n"
         "  A tracer advected by a periodic Taylor-Green vortex on N^3 nodes (default 48), split into 3-D\n"
         "  blocks over the P ranks, rendered in situ by vismo::Renderer as FILE configures it (default\n"
         "  apps/insitu_demo/insitu_demo.yaml). Steps 0..S (default 40); dt = C * spacing / max speed sum,\n"
         "  C in (0, 1] (default 0.5). --output DIR replaces the file's output.directory (the file is then\n"
         "  read once; without it the renderer re-reads the file when it changes). --trap-fp arms the\n"
         "  floating-point traps of -ffpe-trap=invalid,zero,overflow.\n"
         "  Prints, per step, the step's wall time and how long publish kept the simulation (slowest rank).\n";
}

}  // namespace insitu_demo
