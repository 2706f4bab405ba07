#include "isa/record/recording_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>
#include <utility>

namespace isa::record {
namespace {

// A row is at most RowBuilder::kCapacity bytes: the buffer never has to grow past this.
constexpr std::size_t kRowReserve = 1024;

[[noreturn]] void throw_errno(const std::string& what, const std::string& path) {
  throw std::system_error(errno, std::generic_category(), what + " " + path);
}

}  // namespace

RecordingFile::RecordingFile(std::string path, std::string_view header, FlushPolicy flush,
                             std::int64_t now_ns)
    : path_(std::move(path)), flush_policy_(flush), opened_ns_(now_ns) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_errno("cannot create", path_);
  buffer_.reserve(flush_policy_.max_buffered_bytes + kRowReserve);
  try {
    write_all(header);
  } catch (const std::system_error&) {
    ::close(fd_);  // no destructor runs for a constructor that throws
    throw;
  }
}

RecordingFile::~RecordingFile() {
  try {
    close();
  } catch (const std::system_error&) {
    // Destruction during unwinding: the error that matters was reported already.
  }
}

void RecordingFile::append_row(std::string_view row, std::int64_t now_ns) {
  if (buffer_.empty()) oldest_buffered_ns_ = now_ns;
  buffer_.append(row);
  ++rows_;
  flush_if_due(now_ns);
}

void RecordingFile::flush_if_due(std::int64_t now_ns) {
  if (buffer_.empty()) return;
  if (buffer_.size() >= flush_policy_.max_buffered_bytes ||
      now_ns - oldest_buffered_ns_ >= flush_policy_.max_interval_ns)
    flush();
}

void RecordingFile::flush() {
  if (buffer_.empty()) return;
  write_all(buffer_);
  buffer_.clear();
}

void RecordingFile::close() {
  if (fd_ < 0) return;
  try {
    flush();
  } catch (const std::system_error&) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw_errno("cannot close", path_);
}

void RecordingFile::write_all(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno("cannot write", path_);
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
    written_bytes_ += static_cast<std::uint64_t>(n);
  }
}

}  // namespace isa::record
