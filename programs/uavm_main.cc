// uavm_main.cc — The `uavm` program: one subcommand per way of flying a mission.
//
//   uavm sim MISSION --world WORLD [--seed N] [--mode M] [--report DIR] ...   (commands/sim_command.cc)
//   uavm repl --world WORLD [MISSION] ...                                     (commands/repl_command.cc)
//   uavm run --lcm URL --mission MISSION ...                                  (commands/run_command.cc)
//   uavm replay LOG [--mission MISSION] ...                                   (commands/run_command.cc)
//   uavm attach SOCKET | HOST:PORT [--token-file F]                           (commands/attach_command.cc)
//   uavm test FILES...                                                        (commands/test_command.cc)
//   uavm worldgen --seed N [--class C] [--out FILE]                           (commands/worldgen_command.cc)
//   uavm campaign MANIFEST [-j N] [--out DIR] | --gather DIR | --compare A B   (commands/campaign_command.cc)
//
// CLI11 parses the arguments (--opt=value and --opt value, `--` ends the options); --help
// goes to stdout (exit 0), usage errors to stderr as one line naming the option (exit 2).
// A new command is a file in commands/ with an Add...Command function, added here.
#include <csignal>
#include <memory>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "programs/commands/common.h"
#include "programs/version.h"

using namespace uavm::programs::cli;

int main(int argc, char** argv) {
  CLI::App uavm("uavm — a Lua-scriptable mission engine that guides a multirotor UAV through an open window\n"
                "into a building and around its rooms (docs/ in the sources, `man uavm` when installed).",
                "uavm");
  uavm.set_version_flag("--version", "uavm " UAVM_VERSION, "print the version and exit");
  uavm.require_subcommand(1, 1);
  auto help = std::make_shared<HelpFormatter>();  // before the commands: they inherit it
  help->column_width(28);
  uavm.formatter(help);
  uavm.footer(
      "\nRun `uavm COMMAND --help` for a command's options.\n\n"
      "Examples:\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --seed 3\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --realtime --socket /tmp/u.sock\n"
      "  uavm attach /tmp/u.sock\n"
      "  uavm repl --world examples/worlds/mbzirc_building.lua\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --lcm 'udpm://239.255.76.67:7667?ttl=0'\n"
      "  uavm replay mission.lcmlog --mission missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua\n"
      "  uavm test tests/missions/*_test.lua\n"
      "  uavm worldgen --seed 3 --class corner --out corner_3.lua\n"
      "  uavm campaign tests/campaign/small.lua -j 2 --out build/small");
  const std::vector<Command> commands = {AddSimCommand(uavm),    AddRunCommand(uavm),    AddReplayCommand(uavm),
                                         AddReplCommand(uavm),   AddAttachCommand(uavm), AddTestCommand(uavm),
                                         AddWorldgenCommand(uavm),  AddCampaignCommand(uavm)};
  // A first word that is no command: named (CLI11 would only say one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const Command& c : commands) {
      names += (names.empty() ? "" : ", ") + c.app->get_name();
      known = known || c.app->get_name() == argv[1];
    }
    if (!known) {
      std::fprintf(stderr, "uavm: unknown command '%s' (%s; uavm --help)\n", argv[1], names.c_str());
      return kBadInput;
    }
  }
  try {
    uavm.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return uavm.exit(e);  // --help, --version: to stdout
    // One line on stderr that names the command and the option.
    std::string command;
    for (const Command& c : commands)
      if (c.app->parsed()) command = " " + c.app->get_name();
    std::string what = e.what();
    for (char& ch : what) ch = ch == '\n' ? ' ' : ch;
    std::fprintf(stderr, "uavm%s: %s (uavm%s --help)\n", command.c_str(), what.c_str(), command.c_str());
    return kBadInput;
  }
  std::signal(SIGINT, [](int) { g_interrupted = true; });
  std::signal(SIGTERM, [](int) { g_interrupted = true; });
  for (const Command& c : commands)
    if (c.app->parsed()) return c.run();
  return kBadInput;  // require_subcommand: not reached
}
