#include "erd/cli/cmd_windows.h"

#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/error.h"
#include "erd/eval/recorded_predictions.h"
#include "erd/io/atomic_file.h"
#include "erd/io/npy.h"

namespace erd::cli {
CLI::App* add_windows(CLI::App& app, WindowsFlags& flags) {
  CLI::App* cmd = app.add_subcommand(
      "windows",
      "List the test windows of a protocol (subject 5, 25 fps) and write their observed frames "
      "for another program to predict from (erd score scores the predictions)");
  add_data_flags(*cmd, flags.data);
  cmd->add_option("--protocol", flags.protocol,
                  "Test windows: srnn8 (the standard 8 per action), w256 (256 per action, "
                  "HisRepItself), all (every start, --stride frames apart)")
      ->check(CLI::IsMember({"srnn8", "w256", "all"}))
      ->capture_default_str();
  cmd->add_option("--stride", flags.stride, "--protocol all: 25 fps frames between window starts")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--observe", flags.observe,
                  "Observed frames before the first predicted one, in the listing and the "
                  "prefixes (erd eval's models observe 50)")
      ->check(CLI::Range(1, 66))
      ->capture_default_str();
  cmd->add_option("--actions", flags.actions,
                  "Comma-separated actions, or all (untestable ones are named on stderr and in "
                  "the JSON, without windows)")
      ->capture_default_str();
  cmd->add_option("--format", flags.format, "Listing on stdout: csv or json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_option("--out", flags.out, "Also write the listing (with a provenance header) here");
  cmd->add_option("--prefixes", flags.prefixes,
                  "Write the observed frames of every window to this .npz: one float32 array "
                  "per testable action, named after it, [windows, observe, 99] exp maps");
  return cmd;
}

int run_windows(const WindowsFlags& flags, bool quiet) {
  eval::TestProtocol protocol;
  protocol.windows = eval::parse_window_protocol(flags.protocol);
  protocol.stride = flags.stride;
  const std::vector<std::string> actions = data::parse_actions(flags.actions);
  ERD_CHECK(!flags.prefixes || flags.prefixes->ends_with(".npz"), ErrorKind::kInvalidArgument,
            "--prefixes ", *flags.prefixes, ": expected a file name ending in .npz");
  const auto data_dir = data::resolve_data_dir(flags.data.data);
  const data::H36mDataset dataset(data_dir);
  StderrProgress progress(quiet);
  const eval::TestSet test = eval::load_test_set(dataset, actions, progress, protocol);
  const std::vector<eval::WindowListing> windows = eval::list_windows(test, flags.observe);
  for (const auto& a : test.actions) {
    if (!a.testable() && !quiet) {
      std::cerr << "note: " << a.action << " is not testable (missing";
      for (const auto& m : a.missing) std::cerr << " " << m;
      std::cerr << "); it has no windows\n";
    }
  }
  const auto render = [&](const std::vector<std::string>& prov) {
    return flags.format == "csv" ? eval::listing_csv(windows, prov)
                                 : eval::listing_json(test, windows, flags.observe, prov);
  };
  std::cout << render({}) << std::flush;
  if (flags.out) io::write_file_atomic(*flags.out, render(provenance(data_dir.string())));
  if (flags.prefixes) {
    io::write_npz(*flags.prefixes, eval::prefix_arrays(test, flags.observe));
    if (!quiet)
      std::cerr << "wrote " << *flags.prefixes << " (" << windows.size() << " windows, "
                << flags.observe << " observed frames each)\n";
  }
  return 0;
}

}  // namespace erd::cli
