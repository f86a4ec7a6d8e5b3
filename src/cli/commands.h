// The subcommands of the `hotrack` tool. Each registers its options on the app and returns
// the function that runs it (returning the process exit code).
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace hotrack_cli {

using Command = std::function<int()>;

Command addInfoCommand(CLI::App& app);
Command addSynthCommand(CLI::App& app);
Command addModelCommand(CLI::App& app);
Command addEvalCommand(CLI::App& app);
Command addTrackCommand(CLI::App& app);
Command addEvalForestCommand(CLI::App& app);
Command addTrainForestCommand(CLI::App& app);

}  // namespace hotrack_cli
