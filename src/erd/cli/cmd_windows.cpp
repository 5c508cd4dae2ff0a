#include "erd/cli/cmd_windows.h"

#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/error.h"
#include "erd/eval/recorded_predictions.h"
#include "erd/io/atomic_file.h"
#include "erd/io/npy.h"
#include "erd/io/table.h"

namespace erd::cli {
namespace {

std::string listing_csv(const std::vector<eval::WindowListing>& windows,
                        const std::vector<std::string>& provenance) {
  io::Table t;
  t.header = {"action", "window", "subaction", "first_observed", "first_predicted"};
  for (const auto& w : windows) {
    t.rows.push_back({w.action, std::to_string(w.window), std::to_string(w.subaction),
                      std::to_string(w.first_observed), std::to_string(w.first_predicted)});
  }
  std::string out;
  for (const auto& line : provenance) out += "# " + line + "\n";
  return out + io::to_csv(t);
}

std::string listing_json(const eval::TestSet& test, const std::vector<eval::WindowListing>& windows,
                         Index observe, const std::vector<std::string>& provenance) {
  std::string out = "{\n  \"provenance\": [";
  for (std::size_t i = 0; i < provenance.size(); ++i)
    out += (i ? ", " : "") + io::json_string(provenance[i]);
  out +=
      "],\n  \"protocol\": " + io::json_string(eval::window_protocol_name(test.protocol.windows)) +
      ",\n  \"stride\": " + std::to_string(test.protocol.stride) +
      ",\n  \"fps\": 25,\n  \"observed_frames\": " + std::to_string(observe) +
      ",\n  \"predicted_frames\": " + std::to_string(data::kFutureFrames) + ",\n  \"actions\": [";
  for (std::size_t a = 0; a < test.actions.size(); ++a) {
    const auto& ta = test.actions[a];
    out += std::string(a ? "," : "") + "\n    {\"action\": " + io::json_string(ta.action);
    if (!ta.testable()) {
      out += ", \"missing\": [";
      for (std::size_t m = 0; m < ta.missing.size(); ++m)
        out += (m ? ", " : "") + io::json_string(ta.missing[m]);
      out += "]}";
      continue;
    }
    out += ", \"windows\": [";
    bool first = true;
    for (const auto& w : windows) {
      if (w.action != ta.action) continue;
      out += std::string(first ? "" : ", ") + "{\"subaction\": " + std::to_string(w.subaction) +
             ", \"first_observed\": " + std::to_string(w.first_observed) +
             ", \"first_predicted\": " + std::to_string(w.first_predicted) + "}";
      first = false;
    }
    out += "]}";
  }
  return out + "\n  ]\n}\n";
}

}  // namespace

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
    return flags.format == "csv" ? listing_csv(windows, prov)
                                 : listing_json(test, windows, flags.observe, prov);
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
