#include "stiffrt/common/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <span>

#include "stiffrt/common/fd_write.hpp"

namespace stiffrt::common {
namespace {

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}
std::string base_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string temporary_name(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  const std::string dir = directory_of(target);
  return (dir == "/" ? std::string() : dir) + "/." + base_of(target) + ".tmp." + std::to_string(::getpid()) + "." +
         std::to_string(counter.fetch_add(1));
}

}  // namespace

OutputFile::OutputFile(std::string path, std::string what) : path_(std::move(path)), what_(std::move(what)) {
  if (path_.empty()) throw OutputError(what_ + ": an empty path", path_);
  struct stat st {};
  const bool exists = ::stat(path_.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw OutputError(what_ + " " + path_ + ": is a directory", path_);
  if (exists && !S_ISREG(st.st_mode)) {
    mode_ = Mode::kInPlace;
    // O_NONBLOCK: a FIFO without a reader fails now (ENXIO) instead of
    // blocking the open until someone reads.
    fd_ = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 && errno == ENXIO) {
      throw OutputError(what_ + " " + path_ + ": a FIFO with no reader (start the reader first)", path_);
    }
    if (fd_ < 0) fail("cannot open for writing", errno, "nothing written");
    return;
  }
  // A symlink to a regular file: the rename must replace the file, not the link.
  target_ = path_;
  if (exists) {
    char resolved[PATH_MAX];
    if (::realpath(path_.c_str(), resolved) != nullptr) target_ = resolved;
  }
  open_temporary(target_);
}

void OutputFile::open_temporary(const std::string& target) {
  temporary_ = temporary_name(target);
  // 0666 and the umask: the mode a plain create would give.
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ >= 0) return;
  const int e = errno;
  temporary_.clear();
  // No room for a temporary in the directory, but the file itself writable.
  if ((e == EACCES || e == EPERM || e == EROFS) && ::access(target.c_str(), W_OK) == 0) {
    fd_ = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ >= 0) {
      mode_ = Mode::kTruncate;
      return;
    }
  }
  fail("cannot create a file in " + directory_of(target), e, "nothing written");
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

void OutputFile::fail(const std::string& doing, int error, const std::string& consequence) {
  throw OutputError(what_ + " " + path_ + ": " + doing + ": " + std::strerror(error) + " (" + consequence + ")", path_);
}

void OutputFile::write_or_give_up(std::string_view text) {
  const std::span<const char> bytes(text.data(), text.size());
  const int limit_ms = mode_ == Mode::kInPlace ? kOutputStallLimitMs : -1;
  const FdWriteResult w = write_fd(fd_, bytes, limit_ms);
  written_ += w.written;
  const int error = w.stalled ? ETIMEDOUT : w.error;
  if (error == 0) return;
  done_ = true;
  switch (mode_) {
    case Mode::kInPlace:
      fail(w.stalled ? "the reader took nothing for " + std::to_string(kOutputStallLimitMs / 1000) + " s"
                     : "write failed",
           error, std::to_string(written_) + " bytes written; the reader saw an incomplete file");
    case Mode::kTruncate: {
      const bool emptied = ::ftruncate(fd_, 0) == 0;
      fail("write failed", error, emptied ? "truncated to 0 bytes" : "left incomplete, and truncating it failed too");
    }
    case Mode::kTemporary:
      ::close(fd_);
      fd_ = -1;
      ::unlink(temporary_.c_str());
      temporary_.clear();
      fail("write failed", error, "the file was not written; an earlier one of that name is unchanged");
  }
}

void OutputFile::append(std::string_view text) {
  if (done_ || fd_ < 0) throw OutputError(what_ + " " + path_ + ": appended to after it was done (a bug)", path_);
  // Written over the file itself, streamed bytes would be a shorter file
  // that looks complete after a kill: held until the commit instead.
  if (mode_ == Mode::kTruncate) {
    held_.append(text);
    return;
  }
  write_or_give_up(text);
}

void OutputFile::commit(std::string_view text) {
  if (done_ || fd_ < 0) throw OutputError(what_ + " " + path_ + ": written twice (a bug)", path_);
  if (mode_ == Mode::kTruncate && ::ftruncate(fd_, 0) != 0) {
    done_ = true;
    fail("cannot truncate", errno, "file unchanged");
  }
  if (!held_.empty()) {
    held_.append(text);
    write_or_give_up(held_);
  } else {
    write_or_give_up(text);
  }
  done_ = true;
  switch (mode_) {
    case Mode::kInPlace:
      return;
    case Mode::kTruncate:
      if (::fsync(fd_) != 0) {
        const int e = errno;
        const bool emptied = ::ftruncate(fd_, 0) == 0;
        fail("write failed", e, emptied ? "truncated to 0 bytes" : "left incomplete, and truncating it failed too");
      }
      return;
    case Mode::kTemporary: {
      // fsync before rename: after a crash the name holds the old file or the
      // whole new one, never a new name with missing blocks.
      int e = 0;
      if (::fsync(fd_) != 0 && errno != EINVAL) e = errno;
      const int closed = ::close(fd_);  // the descriptor is gone even when close reports an error
      fd_ = -1;
      if (e == 0 && closed != 0) e = errno;
      if (e == 0 && ::rename(temporary_.c_str(), target_.c_str()) != 0) e = errno;
      if (e != 0) {
        ::unlink(temporary_.c_str());
        temporary_.clear();
        fail("write failed", e, "the file was not written; an earlier one of that name is unchanged");
      }
      temporary_.clear();
      return;
    }
  }
}

void write_output_file(const std::string& path, std::string_view text, const std::string& what) {
  OutputFile(path, what).commit(text);
}

}  // namespace stiffrt::common
