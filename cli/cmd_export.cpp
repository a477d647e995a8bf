// `gmaponet export`: converts a trajectory.json (written by `plan --export json`) to the other
// flight formats.

#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/flight_output.hpp"
#include "core/export/flight_track.hpp"
#include "core/output_files.hpp"

namespace gmaponet::cli {

namespace {

struct ExportOptions {
  std::string trajectory_file;
  std::string formats = "csv,qgc,plan,geojson";
  std::string out_dir;
};

int runExport(const ExportOptions& o) {
  // Everything is parsed and rendered before the first file is written: bad input leaves nothing.
  const auto formats = core::io::parseFlightFormats(o.formats, "--formats");
  const core::io::FlightTrack track = core::io::loadTrajectoryJson(o.trajectory_file);
  core::OutputSet out(o.out_dir);
  addFlightFiles(out, track, formats);
  out.commit();
  const std::vector<std::string> files = out.names();
  std::cout << o.trajectory_file << ": " << track.points.size() << " waypoints\n  wrote " << o.out_dir << "/{";
  for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? "," : "") << files[i];
  std::cout << "}\n";
  return 0;
}

}  // namespace

CommandFn addExportCommand(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Convert a trajectory.json to CSV, QGC WPL 110, QGroundControl .plan, GeoJSON");
  cmd->add_option("--trajectory", opts->trajectory_file, "trajectory.json written by `plan --export json`")->required();
  cmd->add_option("--formats", opts->formats, "Comma-separated: csv, json, qgc, plan, geojson, all")
      ->capture_default_str();
  cmd->add_option("--out", opts->out_dir, "Output folder")->required();
  return [opts] { return runExport(*opts); };
}

}  // namespace gmaponet::cli
