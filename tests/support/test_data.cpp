#include "test_data.hpp"

#include <cstdlib>
#include <filesystem>

namespace lpvimo::test {

std::string shared_data_path(const std::string& relative) {
  // LPVIMO_SHARED_DATA overrides the default location (e.g. when running from elsewhere).
  const char* env = std::getenv("LPVIMO_SHARED_DATA");
  const std::filesystem::path root =
      env ? std::filesystem::path(env) : std::filesystem::path("..") / "shared" / "data";
  const std::filesystem::path p = root / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace lpvimo::test
