#include "trainer/checkpoint/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <string>

#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/safetensors.h"

namespace ptn::ckpt {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// Owns the temporary file until it has been renamed into place; on any failure closes and
// removes it, so that nothing but the old checkpoint is left.
class TempFile {
 public:
  explicit TempFile(std::filesystem::path final_path) : final_(std::move(final_path)), tmp_(temp_path(final_)) {
    // A stale temporary file from a crash is removed rather than truncated, and a new one is
    // created exclusively, so a symbolic link left at that name can never redirect the write.
    ::unlink(tmp_.c_str());
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot create " + tmp_.string());
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(tmp_.c_str());  // only ever the temporary file
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  void write_all(const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) fail("cannot write " + tmp_.string() + (w == 0 ? std::string(": no progress") : std::string()));
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }

  // fsync, close, rename into place, fsync the directory.
  void commit() {
    if (::fsync(fd_) != 0) fail("cannot fsync " + tmp_.string());
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("cannot close " + tmp_.string());
    if (::rename(tmp_.c_str(), final_.c_str()) != 0) fail("cannot rename " + tmp_.string() + " onto it");
    renamed_ = true;
    // The rename is durable only once the directory entry is on disk.
    std::filesystem::path dir = final_.parent_path();
    if (dir.empty()) dir = ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) fail("cannot open directory " + dir.string() + " to fsync it");
    const int rc = ::fsync(dfd);
    const int e = errno;
    ::close(dfd);
    if (rc != 0) {
      errno = e;
      fail("cannot fsync directory " + dir.string());
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    const int e = errno;
    throw CheckpointError(final_.string() + ": " + what + ": " + errno_text(e));
  }

  std::filesystem::path final_, tmp_;
  int fd_ = -1;
  bool renamed_ = false;
};

}  // namespace

std::filesystem::path temp_path(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  return tmp;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  const EncodedHeader h = encode_header(c, path.string());
  TempFile file(path);
  file.write_all(h.prefix.data(), h.prefix.size());
  for (const TensorData* t : h.order) file.write_all(t->bytes.data(), t->bytes.size());
  file.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is rejected below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw CheckpointError(name + ": cannot open: " + errno_text(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw CheckpointError(name + ": cannot stat: " + errno_text(errno));
  if (!S_ISREG(st.st_mode)) throw CheckpointError(name + ": not a regular file");
  std::vector<std::uint8_t> bytes;
  try {
    bytes.resize(static_cast<std::size_t>(st.st_size));
  } catch (const std::bad_alloc&) {
    throw CheckpointError(name + ": " + std::to_string(st.st_size) + " bytes do not fit in memory");
  }
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t r = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw CheckpointError(name + ": read failed: " + errno_text(errno));
    if (r == 0) throw CheckpointError(name + ": file shrank while being read");
    got += static_cast<std::size_t>(r);
  }
  return parse_checkpoint(bytes, name);
}

}  // namespace ptn::ckpt
