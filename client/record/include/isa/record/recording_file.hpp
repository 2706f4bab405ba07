// One CSV file of a recording: its header block written at once, then whole rows.
//
// Rows are collected in a buffer that only ever holds whole rows, and handed to the kernel in
// one write() when the buffer is full or the flush interval has passed: a crash, SIGKILL or
// abort loses at most the rows of the last interval, and the file always ends on a row
// boundary (short writes and EINTR are retried until the whole buffer is out). The file is
// created exclusively: an existing file is never overwritten.
//
// Not real-time. append_row() allocates nothing (the buffer is reserved at open); errors
// throw std::system_error naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace isa::record {

struct FlushPolicy {
  std::size_t max_buffered_bytes = 64 * 1024;  // write out when this much is waiting
  std::int64_t max_interval_ns = 100'000'000;  // ... or when the oldest waiting row is this old
};

class RecordingFile {
 public:
  // Creates `path` (fails if it exists) and writes `header` to it at once.
  RecordingFile(std::string path, std::string_view header, FlushPolicy flush, std::int64_t now_ns);
  ~RecordingFile();  // writes out what is buffered (errors ignored: use close() to see them)
  RecordingFile(const RecordingFile&) = delete;
  RecordingFile& operator=(const RecordingFile&) = delete;

  // `row` must be one whole row ending in '\n'.
  void append_row(std::string_view row, std::int64_t now_ns);
  void flush_if_due(std::int64_t now_ns);
  void flush();
  void close();

  const std::string& path() const { return path_; }
  std::int64_t opened_ns() const { return opened_ns_; }
  std::uint64_t size_bytes() const { return written_bytes_ + buffer_.size(); }
  std::uint64_t rows() const { return rows_; }

 private:
  void write_all(std::string_view bytes);

  std::string path_;
  FlushPolicy flush_policy_;
  int fd_ = -1;
  std::string buffer_;
  std::int64_t opened_ns_;
  std::int64_t oldest_buffered_ns_ = 0;
  std::uint64_t written_bytes_ = 0;
  std::uint64_t rows_ = 0;
};

}  // namespace isa::record
