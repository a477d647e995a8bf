// Fuzz target: command-line values with structure — cells "x,y[,z]", grid sizes "WxH[xD]" (judged by
// the resource limits as --procedural and --size are) and export format lists "csv,json,...". The
// first input byte picks the parser; errors must name the option.

#include <cstdint>
#include <string>

#include "core/export/flight_formats.hpp"
#include "core/io/option_values.hpp"
#include "core/resource_limits.hpp"
#include "fuzz/contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gmaponet;
  if (size == 0) return 0;
  const std::string source = "command line";
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto named = [&](const std::string& /*option*/, auto&& parse) {
    return fuzz::parseUnderContract(source, parse);
  };
  // The error must also name the option as its field.
  const auto checkField = [&](const std::string& option, auto&& parse) {
    try {
      (void)parse();
    } catch (const core::InputError& e) {
      fuzz::require(e.field() == option, "error names field '" + e.field() + "', expected " + option);
    } catch (...) {
    }
  };
  switch (data[0] % 3) {
    case 0: {
      const auto parse = [&] { return core::io::parseCellOption(text, "--start"); };
      const auto cell = named("--start", parse);
      if (!cell) checkField("--start", parse);
      if (cell) fuzz::require(text.find(',') != std::string::npos, "a cell needs a comma");
      break;
    }
    case 1: {
      const auto parse = [&] { return core::io::parseGridSizeOption(text, "--procedural"); };
      const auto dims = named("--procedural", parse);
      if (!dims) checkField("--procedural", parse);
      if (dims) {
        // Any size parses; the limits judge it without allocating and without overflow.
        const std::string problem = core::gridLimitProblem((*dims)[0], (*dims)[1], (*dims)[2]);
        if ((*dims)[0] > 0 && (*dims)[1] > 0 && (*dims)[2] > 0 &&
            static_cast<double>((*dims)[0]) * (*dims)[1] * (*dims)[2] >
                static_cast<double>(core::resourceLimits().max_grid_cells)) {
          fuzz::require(problem.find("GMAPONET_MAX_GRID_CELLS") != std::string::npos,
                        "limit message says how to raise it");
        }
      }
      break;
    }
    default: {
      const auto parse = [&] { return core::io::parseFlightFormats(text, "--export"); };
      const auto formats = named("--export", parse);
      if (!formats) checkField("--export", parse);
      if (formats) fuzz::require(!formats->empty() && formats->size() <= 5, "1 to 5 distinct formats");
      break;
    }
  }
  return 0;
}
