// Writes the seed corpora of fuzz/corpus/ from what the project ships: the benchmark files of data/
// (small ones whole, large ones cut to their first lines), the examples of docs/ (comments removed),
// the built-in scenarios, small procedural scenarios and deliveries, a trajectory.json of a flight,
// a small OctoMap tree, and hand-written edge cases. Re-run it after a format changes:
//
//   cmake --build build --target fuzz_make_seeds && build/fuzz/fuzz_make_seeds SOURCE_DIR

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include "core/builtin_scenarios.hpp"
#include "core/export/flight_track.hpp"
#include "core/io/octomap_io.hpp"
#include "core/io/scenario_json.hpp"
#include "core/procedural.hpp"
#include "logistics/delivery.hpp"

namespace fs = std::filesystem;
using namespace gmaponet;

namespace {

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void put(const fs::path& dir, const std::string& name, const std::string& content) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << content;
}

// The first `lines` lines of a file.
std::string head(const fs::path& p, int lines) {
  std::ifstream in(p, std::ios::binary);
  std::string out;
  std::string line;
  for (int i = 0; i < lines && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

// The JSON example of a docs page: the first ```json block, with // comments removed.
std::string docExample(const fs::path& p) {
  const std::string text = readAll(p);
  const auto b = text.find("```json\n");
  const auto e = text.find("```", b + 8);
  std::string block = text.substr(b + 8, e - b - 8);
  return std::regex_replace(block, std::regex("//[^\n]*"), "");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds SOURCE_DIR\n";
    return 2;
  }
  const fs::path src = argv[1];
  const fs::path data = src / "data";
  const fs::path out = src / "fuzz" / "corpus";

  // Moving AI: the 2D maps are small enough whole; scenarios and 3D files are cut.
  for (const auto& e : fs::directory_iterator(data / "movingai" / "2d")) {
    const fs::path p = e.path();
    if (p.extension() == ".map") put(out / "movingai_map", p.filename().string(), readAll(p));
    if (p.extension() == ".scen") put(out / "movingai_scen", p.filename().string(), head(p, 6));
  }
  put(out / "movingai_map", "tiny.map", "type octile\nheight 2\nwidth 3\nmap\n.@T\nSGW\n");
  put(out / "movingai_map", "crlf.map", "type octile\r\nwidth 2\r\nheight 1\r\nmap\r\n.O\r\n");
  put(out / "movingai_scen", "tiny.scen", "version 1\n0\ttiny.map\t3\t2\t0\t0\t2\t1\t2.41421\n");
  put(out / "movingai_3dmap", "Simple.3dmap", readAll(data / "movingai" / "3d" / "Simple.3dmap"));
  put(out / "movingai_3dmap", "A1-head.3dmap", head(data / "movingai" / "3d" / "A1.3dmap", 40));
  put(out / "movingai_3dmap", "tiny.3dmap", "voxel 3 2 2\n0 0 0\n2 1 1\n");
  for (const char* name : {"Simple.3dmap.3dscen", "A1.3dmap.3dscen"}) {
    put(out / "movingai_3dscen", name, head(data / "movingai" / "3d" / name, 8));
  }
  put(out / "movingai_3dscen", "tiny.3dscen", "version 1\ntiny.3dmap\n0 0 1 2 1 0 2.82843 1.0\n");

  // OctoMap: a small tree written by our writer (the shipped maps are 200-400 KB; CTest replays them).
  {
    core::VoxelGrid g(6, 5, 4, 0.25);
    g.setOccupied({1, 1, 0});
    g.setOccupied({4, 3, 2});
    g.setOccupied({2, 2, 3});
    const fs::path tmp = fs::temp_directory_path() / "gmaponet-seed.bt";
    core::io::writeOctomap(g, core::Vec3(-0.5, 0.25, 0.0), tmp.string());
    // The first byte of an octomap_bt input picks the resolution (0: the file's own).
    put(out / "octomap_bt", "small.bt", std::string(1, '\0') + readAll(tmp));
    put(out / "octomap_bt", "small-coarse.bt", std::string(1, '\7') + readAll(tmp));
    fs::remove(tmp);
  }

  // Scenario JSON: the docs example, every built-in, procedural maps with movers and terrain.
  put(out / "scenario_json", "docs-example.json", docExample(src / "docs" / "scenario-format.md"));
  for (const auto& name : core::builtinScenarioNames()) {
    // Large seeds slow every execution down (paper-flight is 0.5 MB); CTest replays them all anyway.
    const std::string text = core::io::toJson(core::builtinScenario(name)).dump(1);
    if (text.size() <= 16384) put(out / "scenario_json", name + ".json", text);
  }
  for (const auto& [nx, ny, nz, movers] : {std::tuple{8, 8, 1, 2}, std::tuple{6, 5, 3, 1}}) {
    core::ProceduralSettings p;
    p.nx = nx;
    p.ny = ny;
    p.nz = nz;
    p.moving = movers;
    p.cell_size_m = 10.0;
    core::Scenario s = core::generateProcedural(p);
    put(out / "scenario_json", s.name + ".json", core::io::toJson(s).dump());
  }

  // Delivery JSON: the docs example and an instance with an embedded scenario.
  put(out / "delivery_json", "docs-example.json", docExample(src / "docs" / "delivery-format.md"));
  {
    logistics::DeliveryInstance d;
    d.name = "seed";
    d.scenario = core::builtinScenario("paper-3d");
    d.depot = {0, 0, 0};
    for (const auto& [name, cell, load] :
         {std::tuple{"a", core::Cell{5, 5, 3}, 1.0}, {"b", core::Cell{0, 5, 2}, 0.5}}) {
      logistics::Customer c;
      c.name = name;
      c.cell = cell;
      c.load_kg = load;
      d.customers.push_back(c);
    }
    d.fleet = {2, 2.0};
    put(out / "delivery_json", "embedded.json", logistics::toJson(d).dump(1));
    const auto j = logistics::toJson(d);
    nlohmann::json b = j;
    b.erase("scenario");
    b["builtin"] = "paper-3d";
    put(out / "delivery_json", "builtin.json", b.dump());
    // With a deadline, a window and the lateness weight (docs/delivery-format.md).
    b["customers"][0]["deadline_s"] = 300;
    b["customers"][1]["window_s"] = {60, 600};
    b["lateness_weight"] = 5;
    put(out / "delivery_json", "timed.json", b.dump());
  }

  // trajectory.json: a short flight with a hover, over the built-in flight area.
  {
    const core::Scenario s = core::builtinScenario("paper-flight");
    core::Trajectory t;
    t.positions_m = {{50, 50, 40}, {150, 50, 40}, {150, 50, 40}, {150, 170, 60}};
    t.speeds_mps = {10, 0, 8};
    t.times_s = {0, 10, 12, 12 + std::sqrt(120.0 * 120 + 20 * 20) / 8};
    t.load_kg = 1.5;
    const auto track = core::io::makeFlightTrack(t, s.world, s.uav, "seed");
    put(out / "trajectory_json", "flight.json", core::io::trajectoryJson(track).dump(1));
  }

  // CVRPLIB: the shipped instances and solutions, and an explicit-matrix instance.
  for (const auto& e : fs::directory_iterator(data / "vrp" / "cvrp")) {
    const fs::path p = e.path();
    put(out / (p.extension() == ".vrp" ? "cvrplib_vrp" : "cvrplib_sol"), p.filename().string(), readAll(p));
  }
  put(out / "cvrplib_vrp", "explicit.vrp",
      "NAME : x\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : LOWER_ROW\n"
      "CAPACITY : 10\nEDGE_WEIGHT_SECTION\n4\n5 3\nDEMAND_SECTION\n1 0\n2 4\n3 5\nDEPOT_SECTION\n1\n-1\nEOF\n");

  // Solomon VRPTW: the head of each shipped instance (the depot and 10 customers; CTest replays the
  // whole files), and a tiny instance. Byte 0 (the name's first letter) picks the distance convention.
  for (const char* name : {"C101.txt", "R101.txt"})
    put(out / "solomon", name, head(data / "vrp" / "solomon" / name, 20));
  put(out / "solomon", "tiny.txt",
      "T1\n\nVEHICLE\nNUMBER     CAPACITY\n  2         10\n\nCUSTOMER\n"
      "CUST NO.  XCOORD.   YCOORD.    DEMAND   READY TIME  DUE DATE   SERVICE   TIME\n\n"
      "    0      0         0          0          0        100          0\n"
      "    1      3         4          4          0         20          2\n"
      "    2      6         8          5         10         40          2\n");

  // Command-line values: the first byte picks the parser (0 cell, 1 grid size, 2 format list).
  put(out / "cli_options", "cell2", std::string(1, '\0') + "3,4");
  put(out / "cli_options", "cell3", std::string(1, '\0') + "-1,20,7");
  put(out / "cli_options", "size2", std::string(1, '\1') + "16x16");
  put(out / "cli_options", "size3", std::string(1, '\1') + "64x64x8");
  put(out / "cli_options", "formats", std::string(1, '\2') + "csv,json,qgc,plan,geojson");
  put(out / "cli_options", "formats-all", std::string(1, '\2') + "all,csv");
  std::cout << "seeds written to " << out << "\n";
  return 0;
}
