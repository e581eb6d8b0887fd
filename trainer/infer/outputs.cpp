#include "trainer/infer/outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string>
#include <system_error>

#include "trainer/infer/error.h"

namespace ptn::infer {

namespace fs = std::filesystem;

void check_writable(const std::vector<fs::path>& files) {
  std::set<fs::path> dirs;
  for (const fs::path& f : files) {
    std::error_code ec;
    const fs::file_status st = fs::status(f, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw InferError(f.string() + ": cannot write the output: exists and is not a regular file");
    dirs.insert(f.parent_path().empty() ? fs::path(".") : f.parent_path());
  }
  for (const fs::path& d : dirs) {
    const fs::path probe = d / (".ptn-write-probe-" + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) throw InferError(d.string() + ": cannot write outputs there: " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
  }
}

}  // namespace ptn::infer
