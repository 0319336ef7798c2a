#include "riskplan_test/geotiff_missions.hpp"

#include <gtest/gtest.h>

#include <string>

#include "riskplan/core/raster_io.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {

std::filesystem::path write_geotiff_example(const std::string& example,
                                            const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path examples = source_dir() / "missions" / "examples";
  const std::string text = read_text(examples / example);
  // Each "file: NAME" (NAME up to ',', '}' or a space) is a layer file.
  const std::string key = "file: ";
  std::string out;
  std::size_t done = 0;
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
    at += key.size();
    const std::size_t end = text.find_first_of(",} \n", at);
    const fs::path from = examples / text.substr(at, end - at);
    EXPECT_TRUE(fs::is_regular_file(from)) << from;
    fs::path to = dir / from.filename();
    if (from.extension() == ".asc") {
      to.replace_extension(".tif");
      write_raster(to, read_raster(from));
    } else {
      fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    }
    out += text.substr(done, at - done) + to.filename().string();
    done = end;
  }
  out += text.substr(done);
  const fs::path mission = dir / example;
  write_text(mission, out);
  return mission;
}

}  // namespace riskplan::test
